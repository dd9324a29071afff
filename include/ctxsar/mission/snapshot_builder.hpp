#pragma once
/// @file
/// Td/c of the mission: turns the S modules' numbers into one immutable context snapshot per
/// context cycle (DESIGN §3.3). Keeps the bounded histories (battery, stalls, poses) between
/// cycles.

#include <ctxsar/context/snapshot.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::mission {

struct SnapshotBuilderOptions {
  /// Battery samples, pose samples and finished stalls older than this (s) are dropped, so a
  /// snapshot's size does not grow with mission time (DESIGN §3.3: "e.g. the last 120 s").
  double history_window_s = 120.0;
};

/// What the S modules report at the instant of a snapshot (the robot's estimates, not ground
/// truth). Positions in the map frame, metres; times in simulated seconds.
struct SInputs {
  double time_s = 0.0;
  context::Pose2 robot_pose;          ///< the localisation's estimate
  double battery_level = 1.0;         ///< in [0, 1]
  std::vector<context::Point2> plan;  ///< the navigator's remaining waypoints
  std::vector<context::Detection> detections;
  std::optional<int> current_victim;
  context::ElevationFlags elevation;
  std::vector<context::Point2> critical;  ///< critical cells near the robot and its frontiers
  std::vector<context::FrontierInfo> frontiers;
};

/// Owned by the S loop's thread; not thread-safe. The snapshots it returns are immutable and
/// may be shared with any thread.
class SnapshotBuilder {
 public:
  /// `map` is shared with every snapshot; `map_path` is written as the snapshot's `map`
  /// (give it absolute). Throws ctxsar::LogicError on a null map or a non-positive window.
  SnapshotBuilder(std::shared_ptr<const world::AprioriMap> map, std::string map_path,
                  SnapshotBuilderOptions options = {});

  /// Feeds the navigator's typed stall status (NavStatus::Stalled) at time t_s, every S step.
  /// A rising edge opens a stall interval [t, null), a falling edge closes it. Times must not
  /// decrease (throws ctxsar::LogicError).
  void observeStall(double t_s, bool stalled);

  /// Records the battery and pose samples of `in` and returns the snapshot at in.time_s, with
  /// the histories trimmed to the window. Throws ctxsar::LogicError when time decreases.
  context::SnapshotPtr build(const SInputs& in);

  const std::vector<context::StallInterval>& stalls() const { return stalls_; }

 private:
  void trim(double now_s);

  std::shared_ptr<const world::AprioriMap> map_;
  std::string map_path_;
  SnapshotBuilderOptions options_;
  std::vector<context::BatterySample> battery_;
  std::vector<context::PoseSample> poses_;
  std::vector<context::StallInterval> stalls_;
  double last_stall_t_s_ = -1e300;
  double last_build_t_s_ = -1e300;
};

}  // namespace ctxsar::mission
