// The parameter timeline: decisions.jsonl read back into lanes, drawn into a real PNG.
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/parameter_timeline.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "support/expect_error.hpp"
#include "support/png_image.hpp"

using namespace ctxsar;
using mission::ParameterTimeline;
using mission::TimelineMarks;
namespace fs = std::filesystem;

namespace {

using ctxsar::testing::readPng;
using Png = ctxsar::testing::PngImage;

// Two parameters; a failed cycle; a good and a bad reload; a line of a type this reader does not
// know; a blank line.
const char* kLog =
    R"({"type":"change","t":0.0,"param":"max_speed","old":"mediumSpeed","new":"highSpeed","rule":"prolog/rules/context.pl:108"}
{"type":"change","t":0.0,"param":"mob_weight","old":"highMobWeight","new":"lowMobWeight","rule":"prolog/rules/context.pl:40"}
{"type":"change","t":12.0,"param":"max_speed","old":"highSpeed","new":"lowSpeed","rule":"prolog/rules/context.pl:99"}
{"type":"cycle_error","t":20.0,"error":"inference limit exceeded"}

{"type":"reload","t":30.0,"ok":true,"file":"prolog/rules/context.pl","error":null}
{"type":"some_future_kind","t":31.0}
{"type":"reload","t":40.0,"ok":false,"file":"prolog/rules/context.pl","error":"context.pl:3: syntax error"}
{"type":"change","t":50.0,"param":"max_speed","old":"lowSpeed","new":"mediumSpeed","rule":"default"}
)";

class ParameterTimelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("ctxsar_parameter_timeline_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& text, const std::string& name = "decisions.jsonl") {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  fs::path dir_;
};

TEST_F(ParameterTimelineTest, LanesInOrderOfFirstAppearanceWithLevelsLowToHigh) {
  const ParameterTimeline tl = mission::readParameterTimeline(write(kLog));
  ASSERT_EQ(tl.lanes.size(), 2u);
  EXPECT_EQ(tl.lanes[0].param, "max_speed");
  EXPECT_EQ(tl.lanes[1].param, "mob_weight");
  EXPECT_EQ(tl.lanes[0].levels, (std::vector<std::string>{"lowSpeed", "mediumSpeed", "highSpeed"}));
  EXPECT_EQ(tl.lanes[1].levels, (std::vector<std::string>{"lowMobWeight", "highMobWeight"}));
  // The old value at t = 0, then each change.
  ASSERT_EQ(tl.lanes[0].steps.size(), 4u);
  EXPECT_EQ(tl.lanes[0].steps[0].value, "mediumSpeed");
  EXPECT_EQ(tl.lanes[0].steps[1].value, "highSpeed");
  EXPECT_EQ(tl.lanes[0].steps[1].rule, "prolog/rules/context.pl:108");
  EXPECT_DOUBLE_EQ(tl.lanes[0].steps[2].t_s, 12.0);
  EXPECT_EQ(tl.lanes[0].steps[3].value, "mediumSpeed");
  ASSERT_EQ(tl.reloads.size(), 2u);
  EXPECT_TRUE(tl.reloads[0].ok);
  EXPECT_FALSE(tl.reloads[1].ok);
  EXPECT_EQ(tl.reloads[1].error, "context.pl:3: syntax error");
  EXPECT_EQ(tl.cycle_errors_s, std::vector<double>{20.0});
  EXPECT_DOUBLE_EQ(tl.last_time_s, 50.0);
}

TEST_F(ParameterTimelineTest, UnrankableValuesKeepTheirOrderOfAppearance) {
  const ParameterTimeline tl = mission::readParameterTimeline(write(
      R"({"type":"change","t":1.0,"param":"motion_planner","old":"coarsePlanner","new":"finePlanner"}
{"type":"change","t":2.0,"param":"go_to_comm","old":null,"new":"true"}
{"type":"change","t":3.0,"param":"go_to_comm","old":"true","new":"false"}
)"));
  ASSERT_EQ(tl.lanes.size(), 2u);
  EXPECT_EQ(tl.lanes[0].levels, (std::vector<std::string>{"coarsePlanner", "finePlanner"}));
  EXPECT_EQ(tl.lanes[1].levels, (std::vector<std::string>{"false", "true"}));
  // "old": null: the lane starts at its first change.
  ASSERT_EQ(tl.lanes[1].steps.size(), 2u);
  EXPECT_DOUBLE_EQ(tl.lanes[1].steps[0].t_s, 2.0);
}

TEST_F(ParameterTimelineTest, PictureHasTheLayoutSizeAndGrowsWithTheParameters) {
  const fs::path one =
      write(R"({"type":"change","t":0.0,"param":"max_speed","old":"mediumSpeed","new":"highSpeed"})"
            "\n",
            "one.jsonl");
  const fs::path two = write(kLog, "two.jsonl");
  TimelineMarks marks;
  marks.width_px = 900;
  marks.end_time_s = 60.0;
  mission::writeParameterTimeline(one, dir_ / "one.png", marks);
  mission::writeParameterTimeline(two, dir_ / "two.png", marks);
  ASSERT_TRUE(fs::exists(dir_ / "one.png"));
  ASSERT_TRUE(fs::exists(dir_ / "two.png"));
  const Png a = readPng(dir_ / "one.png");
  const Png b = readPng(dir_ / "two.png");
  EXPECT_EQ(a.width, 900);
  EXPECT_EQ(b.width, 900);
  const auto La = mission::parameterTimelineLayout(mission::readParameterTimeline(one), marks);
  const auto Lb = mission::parameterTimelineLayout(mission::readParameterTimeline(two), marks);
  EXPECT_EQ(a.height, La.height_px);
  EXPECT_EQ(b.height, Lb.height_px);
  EXPECT_GT(b.height, a.height);
  EXPECT_EQ(La.lane_top_px.size(), 1u);
  EXPECT_EQ(Lb.lane_top_px.size(), 2u);
}

TEST_F(ParameterTimelineTest, StepLineReloadsAndStallsAreWhereTheyHappened) {
  const fs::path log = write(kLog);
  TimelineMarks marks;
  marks.width_px = 1000;
  marks.end_time_s = 100.0;
  marks.stall_onsets_s = {70.0};
  const fs::path png = dir_ / "timeline.png";
  mission::writeParameterTimeline(log, png, marks);
  const Png img = readPng(png);
  const ParameterTimeline tl = mission::readParameterTimeline(log);
  const auto L = mission::parameterTimelineLayout(tl, marks);
  EXPECT_DOUBLE_EQ(L.end_time_s, 100.0);
  // max_speed is highSpeed (level 2) from 0 to 12 s, lowSpeed (level 0) from 12 to 50 s.
  const int x6 = static_cast<int>(L.column(6.0));
  const int x25 = static_cast<int>(L.column(25.0));
  const int high = static_cast<int>(L.levelRow(tl, 0, 2));
  const int low = static_cast<int>(L.levelRow(tl, 0, 0));
  const auto lane_colour = img.at(x6, high);
  EXPECT_GT(lane_colour & 0xff, 150u) << std::hex << lane_colour;  // lane 0 draws blue
  EXPECT_LT((lane_colour >> 16) & 0xff, 60u);
  EXPECT_EQ(img.at(x25, low), lane_colour);
  EXPECT_NE(img.at(x25, high), lane_colour);
  // The last value (mediumSpeed, level 1) extends to the end time.
  const int mid = static_cast<int>(L.levelRow(tl, 0, 1));
  EXPECT_EQ(img.at(static_cast<int>(L.column(99.0)), mid), lane_colour);
  // The reload at 30 s is a green vertical line between the lanes' levels, the failed one at
  // 40 s red, the stall at 70 s orange.
  const int y = L.lane_top_px[1] + 3;
  const int x30 = static_cast<int>(L.column(30.0)), x40 = static_cast<int>(L.column(40.0));
  const int x70 = static_cast<int>(L.column(70.0));
  EXPECT_GT(img.green(x30, y), 120);
  EXPECT_LT(img.red(x30, y), 100);
  EXPECT_GT(img.red(x40, y), 180);
  EXPECT_LT(img.green(x40, y), 100);
  EXPECT_GT(img.red(x70, y), 200);
  EXPECT_GT(img.green(x70, y), 120);
  EXPECT_LT(img.blue(x70, y), 200);
  EXPECT_EQ(img.at(static_cast<int>(L.column(60.0)), y), 0xffffffu);  // nothing at 60 s
  // The failed cycle at 20 s: a red tick in the bottom row of the events strip (3 rows of 16 px
  // under the last lane), nothing there at 25 s.
  const int tick_y = L.lane_bottom_px.back() + 2 * 16 + 8;
  EXPECT_GT(img.red(static_cast<int>(L.column(20.0)), tick_y), 180);
  EXPECT_LT(img.green(static_cast<int>(L.column(20.0)), tick_y), 100);
  EXPECT_EQ(img.at(x25, tick_y), 0xffffffu);
}

TEST_F(ParameterTimelineTest, MalformedLinesAreInputErrorsWithTheirLine) {
  struct Case {
    std::string line;
    std::string expected;
  };
  const Case cases[] = {
      {"{not json", "JSON object"},
      {"[1, 2]", "JSON object"},
      {R"({"t": 1.0})", "\"type\""},
      {R"({"type":"change","param":"max_speed","old":null,"new":"lowSpeed"})", "\"t\""},
      {R"({"type":"change","t":-1,"param":"max_speed","old":null,"new":"lowSpeed"})",
       "non-negative"},
      {R"({"type":"change","t":1,"old":null,"new":"lowSpeed"})", "\"param\""},
      {R"({"type":"change","t":1,"param":"max_speed","old":3,"new":"lowSpeed"})", "\"old\""},
      {R"({"type":"change","t":1,"param":"max_speed","old":null})", "\"new\""},
      {R"({"type":"cycle_error","t":"soon"})", "\"t\""},
      {R"({"type":"reload","t":5.0,"ok":"yes"})", "\"ok\""},
  };
  const std::string good =
      R"({"type":"change","t":0.0,"param":"max_speed","old":"mediumSpeed","new":"highSpeed"})";
  for (const auto& c : cases) {
    const fs::path log = write(good + "\n\n" + c.line + "\n" + good + "\n");
    const InputError e = ctxsar::testing::inputError([&] { mission::readParameterTimeline(log); });
    EXPECT_EQ(e.file(), log.string()) << c.line;
    EXPECT_EQ(e.line(), 3) << c.line;
    EXPECT_TRUE(ctxsar::testing::contains(e.message(), c.expected)) << c.line << " -> " << e.what();
    EXPECT_THROW(mission::writeParameterTimeline(log, dir_ / "x.png"), InputError);
  }
}

TEST_F(ParameterTimelineTest, MissingLogAndUnwritablePictureAreInputErrors) {
  const InputError missing =
      ctxsar::testing::inputError([&] { mission::readParameterTimeline(dir_ / "no_such.jsonl"); });
  EXPECT_EQ(missing.file(), (dir_ / "no_such.jsonl").string());
  const fs::path log = write(kLog);
  const fs::path png = dir_ / "no_such_folder" / "t.png";
  const InputError e =
      ctxsar::testing::inputError([&] { mission::writeParameterTimeline(log, png); });
  EXPECT_EQ(e.file(), png.string());
  EXPECT_TRUE(ctxsar::testing::contains(e.message(), "cannot write"));
}

TEST_F(ParameterTimelineTest, AnEmptyLogStillDrawsAnAxis) {
  const fs::path log = write("");
  TimelineMarks marks;
  marks.end_time_s = 30.0;
  mission::writeParameterTimeline(log, dir_ / "empty.png", marks);
  const Png img = readPng(dir_ / "empty.png");
  EXPECT_EQ(img.width, 1600);
  EXPECT_GT(img.height, 50);
  EXPECT_THROW(mission::parameterTimelineLayout(ParameterTimeline{}, TimelineMarks{{}, 0, "", 100}),
               LogicError);
}

}  // namespace
