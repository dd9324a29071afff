#include <ctxsar/context/context_source.hpp>
#include <ctxsar/context/snapshot_json.hpp>
#include <ctxsar/core/error.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace ctxsar;
using namespace ctxsar::context;

namespace {

const std::filesystem::path kExample = CTXSAR_SOURCE_DIR "/maps/example";

ContextSnapshot parse(const std::string& text) { return parseSnapshot(text, "test.json", kExample, nullptr); }

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(SnapshotJson, MinimalSnapshotIsValid) {
  auto s = parse(R"({"time": 3, "robot_pose": [1, 2, 0.5], "map": "apriori.yaml"})");
  EXPECT_DOUBLE_EQ(s.time_s, 3.0);
  EXPECT_EQ(s.robot_pose, (Pose2{1, 2, 0.5}));
  EXPECT_EQ(s.map_path, (kExample / "apriori.yaml").string());
  EXPECT_TRUE(s.battery.empty());
  EXPECT_FALSE(s.current_victim);
}

TEST(SnapshotJson, ShippedExampleLoadsWithItsMap) {
  JsonContextSource source(kExample / "snapshot_hard_zone.json", cachingMapLoader());
  auto s = source.snapshot();
  ASSERT_TRUE(s->map);
  EXPECT_EQ(s->map->mobilityAt(25.0, 17.0), world::Mobility::Hard);
  EXPECT_EQ(s->frontiers.size(), 3u);
  EXPECT_EQ(s->detections.at(0).id, 3);
  EXPECT_DOUBLE_EQ(s->detections.at(0).z_m, 1.2);
}

TEST(SnapshotJson, RoundTripsThroughToJson) {
  JsonContextSource source(kExample / "snapshot_hard_zone.json", nullptr);
  auto original = *source.snapshot();
  auto again = parseSnapshot(toJson(original), "again", "/", nullptr);
  EXPECT_EQ(again.time_s, original.time_s);
  EXPECT_EQ(again.robot_pose, original.robot_pose);
  EXPECT_EQ(again.battery, original.battery);
  EXPECT_EQ(again.stalls, original.stalls);
  EXPECT_EQ(again.plan, original.plan);
  EXPECT_EQ(again.detections, original.detections);
  EXPECT_EQ(again.current_victim, original.current_victim);
  EXPECT_EQ(again.critical, original.critical);
  EXPECT_EQ(again.frontiers, original.frontiers);
}

TEST(SnapshotJson, HistoriesAnswerTheLatestSampleAtOrBefore) {
  auto s = parse(R"({"time": 20, "robot_pose": [0, 0, 0], "map": "m.yaml",
                     "battery": [[10, 0.9], [15, 0.5]], "stalls": [[2, 5], [18, null]],
                     "pose_history": [[10, 1, 1, 0], [15, 2, 2, 0]]})");
  EXPECT_FALSE(s.batteryAt(9.9));
  EXPECT_DOUBLE_EQ(*s.batteryAt(10), 0.9);
  EXPECT_DOUBLE_EQ(*s.batteryAt(14.9), 0.9);
  EXPECT_DOUBLE_EQ(*s.batteryAt(100), 0.5);
  EXPECT_TRUE(s.stalledAt(2));
  EXPECT_TRUE(s.stalledAt(4.9));
  EXPECT_FALSE(s.stalledAt(5));  // [from, to): free at the instant it ends
  EXPECT_TRUE(s.stalledAt(19));  // open stall
  EXPECT_FALSE(s.stalledAt(17));
  EXPECT_EQ(s.poseAt(12)->x_m, 1);
  EXPECT_EQ(s.poseAt(25)->x_m, 0);  // now or later: the current pose
  EXPECT_FALSE(s.poseAt(5));
}

TEST(SnapshotJson, MalformedJsonNamesTheLine) {
  std::string e = errorOf("{\"time\": 1,\n \"robot_pose\": [1, 2, 3],\n \"map\": \"x\" oops}");
  EXPECT_NE(e.find("test.json:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
}

TEST(SnapshotJson, TruncatedJsonIsAnError) {
  EXPECT_NE(errorOf(R"({"time": 1, "robot_pose": [1, 2)").find("malformed JSON"), std::string::npos);
  EXPECT_NE(errorOf("").find("malformed JSON"), std::string::npos);
}

// Found by fuzz_snapshot (docs/reliability.md): nlohmann reports a number beyond double's range
// as out_of_range, not parse_error, and it escaped the reader.
TEST(SnapshotJson, ANumberOutOfRangeIsMalformedJsonNamingItsLine) {
  const std::string e = errorOf("{\"time\": 1,\n \"robot_pose\": [1, 2, 1e999],\n \"map\": \"x\"}");
  EXPECT_NE(e.find("test.json:2: malformed JSON: number overflow"), std::string::npos) << e;
  EXPECT_NE(errorOf("{\"tims\": [2222222222222222222222e55555555]}").find("malformed JSON"), std::string::npos);
}

TEST(SnapshotJson, MissingRequiredKeysAreNamed) {
  EXPECT_NE(errorOf(R"({"robot_pose": [1, 2, 3], "map": "x"})").find("/time: missing required key"), std::string::npos);
  EXPECT_NE(errorOf(R"({"time": 1, "map": "x"})").find("/robot_pose: missing"), std::string::npos);
  EXPECT_NE(errorOf(R"({"time": 1, "robot_pose": [1, 2, 3]})").find("/map: missing"), std::string::npos);
}

TEST(SnapshotJson, TypeConfusionNamesThePathAndWhatWasExpected) {
  auto base = std::string(R"({"time": 1, "robot_pose": [1, 2, 3], "map": "x", )");
  EXPECT_NE(errorOf(R"({"time": "now", "robot_pose": [1, 2, 3], "map": "x"})").find("/time: expected a number"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"time": 1, "robot_pose": [1, 2], "map": "x"})").find("/robot_pose: expected an array of 3"),
            std::string::npos);
  EXPECT_NE(errorOf(base + R"("battery": [[1, "full"]]})").find("/battery/0/1: expected a number"), std::string::npos);
  EXPECT_NE(errorOf(base + R"("battery": [[1, 1.5]]})").find("/battery/0/1: a battery level is in [0, 1]"),
            std::string::npos);
  EXPECT_NE(errorOf(base + R"("battery": [[5, 0.5], [1, 0.4]]})").find("time order"), std::string::npos);
  EXPECT_NE(errorOf(base + R"("detections": [{"pos": [1, 2]}]})").find("/detections/0/id: missing"), std::string::npos);
  EXPECT_NE(errorOf(base + R"("detections": [{"id": 1.5, "pos": [1, 2]}]})").find("expected an integer"),
            std::string::npos);
  EXPECT_NE(errorOf(base + R"("elevation": {"small_ramp": 1}})").find("expected true or false"), std::string::npos);
  EXPECT_NE(errorOf(base + R"("stalls": [[5, 2]]})").find("a stall ends after it starts"), std::string::npos);
  EXPECT_NE(errorOf(base + R"("frontiers": [{"id": 1, "pos": [0, 0]}, {"id": 1, "pos": [1, 1]}]})")
                .find("duplicate frontier id"),
            std::string::npos);
  EXPECT_NE(errorOf(base + R"("robotpose": 1})").find("/robotpose: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2, 3]").find("expected a JSON object"), std::string::npos);
}

TEST(SnapshotJson, TypeErrorsNameTheLineOfTheValue) {
  const std::string text =
      "{\"time\": 1,\n"
      " \"robot_pose\": [1, 2, 3],\n"
      " \"map\": \"x\",\n"
      " \"battery\": [[1, 0.5],\n"
      "             [2, \"full\"]],\n"
      " \"detections\": [{\"id\": 1, \"pos\": [1, 2]}]}";
  EXPECT_NE(errorOf(text).find("test.json:5: /battery/1/1: expected a number"), std::string::npos) << errorOf(text);
  std::string bad_pose = "{\"time\": 1,\n \"map\": \"x\",\n \"robot_pose\": [1, 2]}";
  EXPECT_NE(errorOf(bad_pose).find("test.json:3: /robot_pose: expected an array of 3"), std::string::npos)
      << errorOf(bad_pose);
  std::string missing_id = "{\"time\": 1, \"robot_pose\": [1, 2, 3], \"map\": \"x\",\n\n \"detections\": [{\"pos\": [1, 2]}]}";
  EXPECT_NE(errorOf(missing_id).find("test.json:3: /detections/0/id: missing required key"), std::string::npos)
      << errorOf(missing_id);
}

TEST(SnapshotJson, AMapThatDoesNotLoadIsReported) {
  try {
    parseSnapshot(R"({"time": 1, "robot_pose": [1, 2, 3], "map": "missing.yaml"})", "s.json", kExample,
                  cachingMapLoader());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/map: cannot load the a priori map"), std::string::npos) << e.what();
  }
}

TEST(SnapshotJson, AMissingFileIsAnInputError) {
  EXPECT_THROW(loadSnapshotFile("/nonexistent/snap.json", nullptr), InputError);
}
