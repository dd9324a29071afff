// The scenario format (docs/scenarios.md): what it reads, the errors it gives, the grid world.

#include <unistd.h>

#include <ctxsar/core/error.hpp>
#include <ctxsar/scenario/grid_world.hpp>
#include <ctxsar/scenario/scenario.hpp>
#include <ctxsar/sim/world.hpp>
#include <ctxsar/world/apriori_map.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace ctxsar;
namespace fs = std::filesystem;

namespace {

class ScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ctxsar_scenario_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& text) {
    const fs::path p = dir_ / "s.yaml";
    std::ofstream(p) << text;
    return p;
  }
  /// The InputError's line and message for a scenario text.
  std::pair<int, std::string> error(const std::string& text) {
    try {
      scenario::Scenario::load(write(text));
    } catch (const InputError& e) {
      EXPECT_EQ(fs::path(e.file()).filename(), "s.yaml");
      return {e.line(), e.message()};
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {0, ""};
  }
  fs::path dir_;
};

const std::string kGrid =
    "grid:\n"
    "  cell_m: 0.5\n"
    "  rows:\n"
    "    - \"######\"\n"
    "    - \"#.rRH#\"\n"
    "    - \"#VE.C#\"\n"
    "    - \"######\"\n"
    "  mobility: [\"eeeeee\", \"emmhhe\", \"e?eeee\", \"eeeeee\"]\n"
    "  victims: m\n";

TEST_F(ScenarioTest, ReadsEveryKey) {
  const auto s = scenario::Scenario::load(
      write(kGrid +
            "start: [0.75, 0.75, 1.0]\nrules: r.pl\nduration_s: 30\nseed: 4\n"
            "events:\n"
            "  - {at_s: 1, type: stall, duration_s: 2}\n"
            "  - {at_s: 2, block: [[0, 0], [1, 1]], width_m: 0.2}\n"
            "  - {at_s: 3, type: battery_drop, by: 0.25}\n"
            "  - {at_s: 4, type: victim_appears, pos: [1.2, 0.8], z: 0.4}\n"
            "  - {at_s: 5, type: sensor_dropout, duration_s: 1, sensors: [laser, victim_sensor]}\n"
            "  - {at_s: 6, type: localization_jump, dx_m: 0.5}\n"
            "  - {at_s: 7, type: planner_failure, duration_s: 3}\n"
            "  - {at_s: 8, type: comm_blackout, duration_s: 3}\n"
            "expect:\n"
            "  - {at_s: 2, param: max_speed, equals: lowSpeed, rule: context.pl:28}\n"
            "  - {at_s: 3, within_s: 5, metric: battery, op: '<=', value: 0.8}\n"
            "  - {at_s: 3, for_s: 5, metric: alive, op: '==', value: true}\n"));
  ASSERT_TRUE(s.grid);
  EXPECT_EQ(s.grid->rows.size(), 4u);
  EXPECT_EQ(s.grid->mobility[1], "emmhhe");
  EXPECT_EQ(s.grid->victims[3], "mmmmmm");
  EXPECT_EQ(s.rules, dir_ / "r.pl");
  EXPECT_EQ(s.seed, 4u);
  ASSERT_EQ(s.events.size(), 8u);
  EXPECT_EQ(s.events[1].type, sim::SimEventType::kObstacleFalls);
  EXPECT_DOUBLE_EQ(s.events[2].by_amount, 0.25);
  EXPECT_EQ(s.events[4].sensors, sim::kSensorLaser | sim::kSensorVictim);
  ASSERT_EQ(s.expectations.size(), 3u);
  EXPECT_EQ(s.expectations[0].line, 24);
  EXPECT_EQ(s.expectations[0].rule, "context.pl:28");
  EXPECT_DOUBLE_EQ(s.expectations[1].within_s, 5.0);
  EXPECT_DOUBLE_EQ(s.expectations[2].value, 1.0);
  for (const auto& e : s.events) EXPECT_NO_THROW(e.validate());
}

TEST_F(ScenarioTest, ErrorsNameTheLineAndWhatWasExpected) {
  const std::string ok_tail =
      "start: [0.75, 0.75]\nexpect:\n  - {at_s: 1, metric: alive, op: '==', value: 1}\n";
  EXPECT_NE(error("world: nowhere\n" + kGrid + ok_tail).second.find("exactly one of 'world'"),
            std::string::npos);
  auto [line, msg] = error(kGrid + "start: [0.25, 0.25]\nexpect: []\n");
  EXPECT_EQ(line, 10);
  EXPECT_NE(msg.find("in a wall"), std::string::npos) << msg;
  std::tie(line, msg) = error(kGrid + "start: [0.75, 0.75]\nexpect: []\n");
  EXPECT_NE(msg.find("non-empty list"), std::string::npos) << msg;
  std::tie(line, msg) = error(kGrid + ok_tail + "events:\n  - {at_s: 1, type: stall}\n");
  EXPECT_EQ(line, 14);
  EXPECT_NE(msg.find("duration_s"), std::string::npos) << msg;
  std::tie(line, msg) =
      error(kGrid + ok_tail + "events:\n  - {at_s: 1, type: battery_drop, to: 0.1, by: 0.2}\n");
  EXPECT_NE(msg.find("exactly one of 'to'"), std::string::npos) << msg;
  std::tie(line, msg) = error(kGrid + ok_tail +
                              "events:\n  - {at_s: 1, type: sensor_dropout, duration_s: 1, "
                              "sensors: [radar]}\n");
  EXPECT_NE(msg.find("unknown sensor 'radar'"), std::string::npos) << msg;
  std::tie(line, msg) = error(kGrid +
                              "start: [0.75, 0.75]\nexpect:\n  - {at_s: 1, metric: "
                              "battery, op: '=<', value: 1}\n");
  EXPECT_EQ(line, 12);
  EXPECT_NE(msg.find("unknown operator '=<'"), std::string::npos) << msg;
  std::tie(line, msg) = error(
      "grid:\n  rows: [\"###\", \"#.#\", \"###\"]\n  mobility: [\"eee\", \"eee\"]\nstart: [1.5, "
      "1.5]\nexpect:\n  - {at_s: 1, metric: alive, op: '==', value: 1}\n");
  EXPECT_NE(msg.find("must match"), std::string::npos) << msg;
}

TEST_F(ScenarioTest, CheckParamsAgainstTheSchema) {
  context::Schema schema({context::ParamSpec{"max_speed",
                                             "navigator",
                                             {{"lowSpeed", 0.3, "m/s"}, {"highSpeed", 1.0, "m/s"}},
                                             0,
                                             context::ParamScope::Cycle}});
  auto s = scenario::Scenario::load(write(
      kGrid + "start: [0.75, 0.75]\nexpect:\n  - {at_s: 1, param: max_speed, equals: lowSpeed}\n"));
  EXPECT_NO_THROW(s.checkParams(schema));
  s.expectations[0].equals = "midSpeed";
  EXPECT_THROW(s.checkParams(schema), InputError);
  s.expectations[0].param = "min_speed";
  EXPECT_THROW(s.checkParams(schema), InputError);
}

TEST_F(ScenarioTest, GridWorldLoadsAsAWorldAndAnAprioriMap) {
  const auto s = scenario::Scenario::load(write(
      kGrid +
      "start: [0.75, 0.75, 0.0]\nexpect:\n  - {at_s: 1, metric: alive, op: '==', value: 1}\n"));
  scenario::writeGridWorld(*s.grid, *s.start, dir_ / "w");
  const sim::World w = sim::World::load(dir_ / "w" / "world.yaml");
  EXPECT_TRUE(w.isWallAt(0.25, 0.25));
  EXPECT_TRUE(w.isFloorAt(0.75, 1.25));
  EXPECT_NEAR(w.roughnessAt(1.25, 1.25), 128.0 / 255.0, 1e-9);  // 'r'
  EXPECT_NEAR(w.roughnessAt(1.75, 1.25), 1.0, 1e-9);            // 'R'
  EXPECT_TRUE(w.isHoleAt(2.25, 1.25));                          // 'H'
  ASSERT_EQ(w.victims().size(), 2u);
  EXPECT_NEAR(w.victims()[0].x_m, 0.75, 1e-9);
  EXPECT_NEAR(w.victims()[0].y_m, 0.75, 1e-9);
  EXPECT_NEAR(w.victims()[1].z_m, scenario::kElevatedVictimZ_m, 1e-9);  // 'E'
  ASSERT_EQ(w.commStations().size(), 1u);
  EXPECT_NEAR(w.commStations()[0].x_m, 2.25, 1e-9);
  const auto a = world::AprioriMap::load(w.aprioriPath());
  EXPECT_EQ(a.commPoints().size(), 1u);
}

}  // namespace
