#include <ctxsar/context/snapshot.hpp>

#include <algorithm>

namespace ctxsar::context {

std::optional<double> ContextSnapshot::batteryAt(double t_s) const {
  // Latest sample at or before t: battery is sorted by time.
  auto it = std::upper_bound(battery.begin(), battery.end(), t_s,
                             [](double t, const BatterySample& s) { return t < s.time_s; });
  if (it == battery.begin()) return std::nullopt;
  return std::prev(it)->level;
}

bool ContextSnapshot::stalledAt(double t_s) const {
  return std::any_of(stalls.begin(), stalls.end(), [t_s](const StallInterval& s) {
    return s.from_s <= t_s && (!s.to_s || t_s < *s.to_s);
  });
}

std::optional<Pose2> ContextSnapshot::poseAt(double t_s) const {
  if (t_s >= time_s) return robot_pose;
  auto it = std::upper_bound(pose_history.begin(), pose_history.end(), t_s,
                             [](double t, const PoseSample& s) { return t < s.time_s; });
  if (it == pose_history.begin()) return std::nullopt;
  return std::prev(it)->pose;
}

const Detection* ContextSnapshot::detection(int id) const {
  for (const auto& d : detections)
    if (d.id == id) return &d;
  return nullptr;
}

const FrontierInfo* ContextSnapshot::frontier(int id) const {
  for (const auto& f : frontiers)
    if (f.id == id) return &f;
  return nullptr;
}

}  // namespace ctxsar::context
