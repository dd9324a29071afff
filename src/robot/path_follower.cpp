#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/path_follower.hpp>
#include <string>

namespace ctxsar::robot {
namespace {

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw LogicError(std::string("PathFollowerOptions.") + field +
                     " must be positive and finite, got " + std::to_string(value));
}

double dist(const Pose2D& p, const Waypoint& w) { return std::hypot(w.x_m - p.x_m, w.y_m - p.y_m); }

}  // namespace

void PathFollowerOptions::validate() const {
  requirePositive(lookahead_m, "lookahead_m");
  requirePositive(waypoint_tolerance_m, "waypoint_tolerance_m");
  requirePositive(goal_tolerance_m, "goal_tolerance_m");
  if (goal_tolerance_m > waypoint_tolerance_m)
    throw LogicError("PathFollowerOptions.goal_tolerance_m (" + std::to_string(goal_tolerance_m) +
                     ") must not exceed waypoint_tolerance_m (" +
                     std::to_string(waypoint_tolerance_m) + ")");
  requirePositive(rotate_in_place_rad, "rotate_in_place_rad");
  if (rotate_in_place_rad > M_PI)
    throw LogicError("PathFollowerOptions.rotate_in_place_rad must be in (0, pi], got " +
                     std::to_string(rotate_in_place_rad));
  requirePositive(heading_gain_per_s, "heading_gain_per_s");
  requirePositive(approach_distance_m, "approach_distance_m");
  requirePositive(min_approach_speed_mps, "min_approach_speed_mps");
}

PathFollower::PathFollower(PathFollowerOptions options) : options_(options) { options_.validate(); }

void PathFollower::setPath(std::vector<Waypoint> path) {
  path_ = std::move(path);
  next_ = path_.size() > 1 ? 1 : 0;
  goal_reached_ = false;
}

void PathFollower::advance(const Pose2D& pose) {
  const std::size_t n = path_.size();
  while (next_ < n) {
    const Waypoint& target = path_[next_];
    if (next_ + 1 == n) {  // the goal: only the goal tolerance counts
      if (dist(pose, target) <= options_.goal_tolerance_m) {
        goal_reached_ = true;
        next_ = n;
      }
      return;
    }
    if (dist(pose, target) <= options_.waypoint_tolerance_m) {
      ++next_;
      continue;
    }
    // Passed: the robot's projection on the segment leading to the waypoint lies beyond it.
    if (next_ > 0) {
      const Waypoint& prev = path_[next_ - 1];
      const double sx = target.x_m - prev.x_m, sy = target.y_m - prev.y_m;
      const double len2 = sx * sx + sy * sy;
      if (len2 > 0.0 && ((pose.x_m - prev.x_m) * sx + (pose.y_m - prev.y_m) * sy) / len2 >= 1.0) {
        ++next_;
        continue;
      }
    }
    return;
  }
}

Waypoint PathFollower::carrot(const Pose2D& pose) const {
  if (next_ == 0) return path_[0];
  // Project the robot on the current segment, then walk lookahead_m along the path.
  const Waypoint& prev = path_[next_ - 1];
  const Waypoint& target = path_[next_];
  const double sx = target.x_m - prev.x_m, sy = target.y_m - prev.y_m;
  const double len2 = sx * sx + sy * sy;
  double t = len2 > 0.0 ? ((pose.x_m - prev.x_m) * sx + (pose.y_m - prev.y_m) * sy) / len2 : 1.0;
  t = std::clamp(t, 0.0, 1.0);
  Waypoint cur{prev.x_m + t * sx, prev.y_m + t * sy};
  double remaining = options_.lookahead_m;
  for (std::size_t i = next_; i < path_.size(); ++i) {
    const double dx = path_[i].x_m - cur.x_m, dy = path_[i].y_m - cur.y_m;
    const double len = std::hypot(dx, dy);
    if (len >= remaining && len > 0.0)
      return {cur.x_m + dx * remaining / len, cur.y_m + dy * remaining / len};
    remaining -= len;
    cur = path_[i];
  }
  return path_.back();
}

VelocityCommand PathFollower::update(const Pose2D& pose, double max_speed_mps,
                                     double max_jog_radps) {
  if (!std::isfinite(max_speed_mps) || max_speed_mps <= 0.0)
    throw LogicError("PathFollower::update: max_speed_mps must be positive and finite, got " +
                     std::to_string(max_speed_mps));
  if (!std::isfinite(max_jog_radps) || max_jog_radps <= 0.0)
    throw LogicError("PathFollower::update: max_jog_radps must be positive and finite, got " +
                     std::to_string(max_jog_radps));
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad))
    throw LogicError("PathFollower::update: the pose must be finite");
  if (path_.empty() || goal_reached_) return {};
  advance(pose);
  if (goal_reached_) return {};

  const Waypoint c = carrot(pose);
  const double cy = std::cos(pose.yaw_rad), sy = std::sin(pose.yaw_rad);
  const double dx = c.x_m - pose.x_m, dy = c.y_m - pose.y_m;
  const double lx = cy * dx + sy * dy, ly = -sy * dx + cy * dy;  // carrot in the robot frame
  const double l2 = lx * lx + ly * ly;
  if (l2 < 1e-12) return {};
  const double alpha = std::atan2(ly, lx);

  VelocityCommand cmd;
  if (std::abs(alpha) > options_.rotate_in_place_rad) {
    cmd.omega_radps =
        std::clamp(options_.heading_gain_per_s * alpha, -max_jog_radps, max_jog_radps);
    return cmd;
  }
  // Remaining length along the path, for the approach ramp.
  double remaining = dist(pose, path_[next_]);
  for (std::size_t i = next_ + 1; i < path_.size(); ++i)
    remaining += std::hypot(path_[i].x_m - path_[i - 1].x_m, path_[i].y_m - path_[i - 1].y_m);
  double v = max_speed_mps;
  if (remaining < options_.approach_distance_m)
    v = std::min(max_speed_mps, std::max(options_.min_approach_speed_mps,
                                         max_speed_mps * remaining / options_.approach_distance_m));
  const double curvature = 2.0 * ly / l2;  // pure pursuit: κ = 2 sin(α) / L
  double omega = curvature * v;
  if (std::abs(omega) > max_jog_radps) {  // stay on the arc, slower
    v = max_jog_radps / std::abs(curvature);
    omega = std::copysign(max_jog_radps, curvature);
  }
  cmd.v_mps = v;
  cmd.omega_radps = omega;
  return cmd;
}

std::optional<Waypoint> PathFollower::nextWaypoint() const {
  if (next_ >= path_.size()) return std::nullopt;
  return path_[next_];
}

std::vector<Waypoint> PathFollower::remainingPath() const {
  if (next_ >= path_.size()) return {};
  return {path_.begin() + static_cast<std::ptrdiff_t>(next_), path_.end()};
}

}  // namespace ctxsar::robot
