// The direct JSON writers (json_text, SnapshotJsonWriter) against nlohmann::json's dump() of the
// same values: byte for byte, since snapshots.jsonl is compared across builds and runs.

#include <ctxsar/context/json_text.hpp>
#include <ctxsar/context/snapshot_json.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace ctxsar::context;

namespace {

std::string number(double v) {
  std::string s;
  json_text::appendNumber(s, v);
  return s;
}

std::string quoted(const std::string& v) {
  std::string s;
  json_text::appendString(s, v);
  return s;
}

/// The snapshot as toJson() wrote it before it wrote text directly: a tree, dumped.
std::string treeJson(const ContextSnapshot& s) {
  using nlohmann::json;
  json j;
  j["time"] = s.time_s;
  j["map"] = s.map_path;
  j["robot_pose"] = {s.robot_pose.x_m, s.robot_pose.y_m, s.robot_pose.yaw_rad};
  if (!s.pose_history.empty()) {
    auto& a = j["pose_history"] = json::array();
    for (const auto& p : s.pose_history)
      a.push_back({p.time_s, p.pose.x_m, p.pose.y_m, p.pose.yaw_rad});
  }
  if (!s.battery.empty()) {
    auto& a = j["battery"] = json::array();
    for (const auto& b : s.battery) a.push_back({b.time_s, b.level});
  }
  if (!s.stalls.empty()) {
    auto& a = j["stalls"] = json::array();
    for (const auto& st : s.stalls)
      a.push_back({st.from_s, st.to_s ? json(*st.to_s) : json(nullptr)});
  }
  if (!s.plan.empty()) {
    auto& a = j["plan"] = json::array();
    for (const auto& p : s.plan) a.push_back({p.x_m, p.y_m});
  }
  if (!s.detections.empty()) {
    auto& a = j["detections"] = json::array();
    for (const auto& d : s.detections)
      a.push_back({{"id", d.id}, {"pos", {d.pos.x_m, d.pos.y_m}}, {"z", d.z_m}});
  }
  if (s.current_victim) j["current_victim"] = *s.current_victim;
  j["elevation"] = {{"small_ramp", s.elevation.small_ramp},
                    {"big_ramp", s.elevation.big_ramp},
                    {"hole_ahead", s.elevation.hole_ahead}};
  if (!s.critical.empty()) {
    auto& a = j["critical"] = json::array();
    for (const auto& p : s.critical) a.push_back({p.x_m, p.y_m});
  }
  if (!s.frontiers.empty()) {
    auto& a = j["frontiers"] = json::array();
    for (const auto& f : s.frontiers) a.push_back({{"id", f.id}, {"pos", {f.pos.x_m, f.pos.y_m}}});
  }
  return j.dump();
}

}  // namespace

TEST(JsonText, DoublesAreWrittenAsDumpWritesThem) {
  const double specials[] = {0.0,
                             -0.0,
                             1.0,
                             -479.0,
                             0.1,
                             1e-5,
                             1e-4,
                             123456789012345.0,
                             1e15,
                             1e16,
                             1e17,
                             1e300,
                             -2.5e-308,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  for (const double v : specials) EXPECT_EQ(number(v), nlohmann::json(v).dump()) << v;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> metres(-300.0, 300.0);
  for (int i = 0; i < 20000; ++i) {
    const double bits = std::bit_cast<double>(rng());  // every exponent, NaNs included
    const double v = i % 2 ? metres(rng) : bits;
    ASSERT_EQ(number(v), nlohmann::json(v).dump()) << std::bit_cast<std::uint64_t>(v);
  }
  for (const std::int64_t n :
       {std::int64_t{0}, std::int64_t{-7}, std::int64_t{123456789},
        std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()}) {
    std::string s;
    json_text::appendNumber(s, n);
    EXPECT_EQ(s, nlohmann::json(n).dump());
  }
}

TEST(JsonText, StringsAreEscapedAsDumpEscapesThem) {
  for (const std::string& s :
       {std::string(), std::string("plain rule_1"), std::string("a \"quoted\" \\ back"),
        std::string("tab\there\nnew line\x01\x1f\x7f"), std::string("caf\xc3\xa9 \xe2\x86\x92 ok"),
        std::string("/slash/"), std::string(1, '\0')})
    EXPECT_EQ(quoted(s), nlohmann::json(s).dump()) << s;
  // Invalid UTF-8 fails as dump() fails, rather than reaching the file.
  EXPECT_THROW(quoted("bad \xff byte"), nlohmann::json::type_error);
}

TEST(JsonText, SnapshotsAreWrittenAsTheirTreeWasDumped) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::uniform_int_distribution<int> count(0, 4);
  SnapshotJsonWriter writer;  // one writer for the whole sequence, as in a mission
  ContextSnapshot s;
  s.map_path = "/maps/example/apriori.yaml";
  for (int cycle = 0; cycle < 300; ++cycle) {
    s.time_s = cycle;
    s.robot_pose = {u(rng), u(rng), u(rng) / 10.0};
    // Histories slide by a sample a cycle, as the snapshot builder keeps them; now and then a
    // sample changes in place (even only its sign bit) or the window empties, so a cached text
    // must never be reused for a sample that is not the same bits.
    s.pose_history.push_back({static_cast<double>(cycle), {u(rng), u(rng), u(rng)}});
    s.battery.push_back({static_cast<double>(cycle), 1.0 - cycle / 1000.0});
    if (s.pose_history.size() > 30) s.pose_history.erase(s.pose_history.begin());
    if (s.battery.size() > 25) s.battery.erase(s.battery.begin(), s.battery.begin() + 2);
    if (cycle % 37 == 5) s.pose_history[s.pose_history.size() / 2].pose.x_m = -0.0;
    if (cycle % 37 == 6) s.pose_history[s.pose_history.size() / 2].pose.x_m = 0.0;
    if (cycle % 53 == 0) s.battery.clear();
    if (cycle % 41 == 0) s.pose_history.clear();
    s.stalls.assign(static_cast<std::size_t>(count(rng) % 3), {u(rng), std::nullopt});
    if (!s.stalls.empty()) s.stalls.front().to_s = u(rng);
    s.plan.assign(static_cast<std::size_t>(count(rng)), {u(rng), u(rng)});
    s.detections.clear();
    for (int i = count(rng); i > 0; --i) s.detections.push_back({i, {u(rng), u(rng)}, u(rng)});
    s.current_victim = cycle % 3 == 0 ? std::optional<int>(cycle) : std::nullopt;
    s.elevation = {cycle % 2 == 0, cycle % 3 == 0, cycle % 5 == 0};
    s.critical.assign(static_cast<std::size_t>(count(rng)), {u(rng), u(rng)});
    s.frontiers.clear();
    for (int i = count(rng); i > 0; --i) s.frontiers.push_back({100 + i, {u(rng), u(rng)}});
    if (cycle == 100) s.pose_history.back().pose.y_m = std::numeric_limits<double>::quiet_NaN();
    ASSERT_EQ(writer.write(s), treeJson(s)) << "cycle " << cycle;
    ASSERT_EQ(toJson(s), treeJson(s)) << "cycle " << cycle;
  }
}
