#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/snapshot_builder.hpp>

#include <algorithm>
#include <cmath>

namespace ctxsar::mission {

SnapshotBuilder::SnapshotBuilder(std::shared_ptr<const world::AprioriMap> map, std::string map_path,
                                 SnapshotBuilderOptions options)
    : map_(std::move(map)), map_path_(std::move(map_path)), options_(options) {
  if (!map_) throw LogicError("SnapshotBuilder: the a priori map is null");
  if (!(options_.history_window_s > 0.0) || !std::isfinite(options_.history_window_s))
    throw LogicError("SnapshotBuilderOptions::history_window_s must be positive and finite");
}

void SnapshotBuilder::observeStall(double t_s, bool stalled) {
  if (!std::isfinite(t_s) || t_s < last_stall_t_s_)
    throw LogicError("SnapshotBuilder::observeStall: time must be finite and non-decreasing");
  last_stall_t_s_ = t_s;
  const bool open = !stalls_.empty() && !stalls_.back().to_s;
  if (stalled && !open) stalls_.push_back({t_s, std::nullopt});
  if (!stalled && open) stalls_.back().to_s = t_s;
}

void SnapshotBuilder::trim(double now_s) {
  const double from = now_s - options_.history_window_s;
  auto old_battery = [&](const context::BatterySample& b) { return b.time_s < from; };
  // Keep the newest sample before the window: batteryLevel(T) at the window's start stays known.
  if (battery_.size() > 1) {
    auto first_in = std::find_if_not(battery_.begin(), battery_.end(), old_battery);
    if (first_in != battery_.begin()) battery_.erase(battery_.begin(), std::prev(first_in));
  }
  std::erase_if(poses_, [&](const context::PoseSample& p) { return p.time_s < from; });
  std::erase_if(stalls_, [&](const context::StallInterval& s) { return s.to_s && *s.to_s < from; });
}

context::SnapshotPtr SnapshotBuilder::build(const SInputs& in) {
  if (!std::isfinite(in.time_s) || in.time_s < last_build_t_s_)
    throw LogicError("SnapshotBuilder::build: time must be finite and non-decreasing");
  last_build_t_s_ = in.time_s;
  const double level = std::clamp(in.battery_level, 0.0, 1.0);
  if (!battery_.empty() && battery_.back().time_s == in.time_s)
    battery_.back().level = level;
  else
    battery_.push_back({in.time_s, level});
  trim(in.time_s);
  auto s = std::make_shared<context::ContextSnapshot>();
  s->time_s = in.time_s;
  s->map_path = map_path_;
  s->map = map_;
  s->robot_pose = in.robot_pose;
  s->pose_history = poses_;  // the past only: poseAt(t >= now) answers the current pose
  if (poses_.empty() || poses_.back().time_s < in.time_s)
    poses_.push_back({in.time_s, in.robot_pose});
  s->battery = battery_;
  s->stalls = stalls_;
  s->plan = in.plan;
  s->detections = in.detections;
  s->current_victim = in.current_victim;
  s->elevation = in.elevation;
  s->critical = in.critical;
  s->frontiers = in.frontiers;
  return s;
}

}  // namespace ctxsar::mission
