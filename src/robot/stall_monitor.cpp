#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/stall_monitor.hpp>
#include <string>

namespace ctxsar::robot {
namespace {

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw LogicError(std::string("StallMonitorOptions.") + field +
                     " must be positive and finite, got " + std::to_string(value));
}

}  // namespace

void StallMonitorOptions::validate() const {
  requirePositive(stall_timeout_s, "stall_timeout_s");
  requirePositive(progress_distance_m, "progress_distance_m");
  requirePositive(progress_angle_rad, "progress_angle_rad");
  requirePositive(escape_distance_m, "escape_distance_m");
  requirePositive(idle_release_s, "idle_release_s");
  requirePositive(min_commanded_speed_mps, "min_commanded_speed_mps");
  requirePositive(min_commanded_jog_radps, "min_commanded_jog_radps");
}

StallMonitor::StallMonitor(StallMonitorOptions options) : options_(options) { options_.validate(); }

void StallMonitor::reset() {
  anchor_.reset();
  last_t_.reset();
  without_progress_s_ = 0.0;
  idle_s_ = 0.0;
  stalled_ = false;
  stall_count_ = 0;
  last_stall_s_.reset();
  last_escape_s_.reset();
  stall_pose_.reset();
}

bool StallMonitor::update(const Pose2D& pose, double t_s, const VelocityCommand& commanded) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad) ||
      !std::isfinite(t_s))
    throw LogicError("StallMonitor::update: pose and time must be finite");
  if (last_t_ && t_s < *last_t_)
    throw LogicError("StallMonitor::update: time went backwards (" + std::to_string(t_s) +
                     " s after " + std::to_string(*last_t_) + " s)");
  const double dt = last_t_ ? t_s - *last_t_ : 0.0;
  last_t_ = t_s;

  if (stalled_ && stall_pose_ &&
      std::hypot(pose.x_m - stall_pose_->x_m, pose.y_m - stall_pose_->y_m) >=
          options_.escape_distance_m) {
    stalled_ = false;
    last_escape_s_ = t_s;
    anchor_ = pose;
    without_progress_s_ = 0.0;
  }

  const bool moving_commanded = std::abs(commanded.v_mps) >= options_.min_commanded_speed_mps ||
                                std::abs(commanded.omega_radps) >= options_.min_commanded_jog_radps;
  if (!anchor_ || !moving_commanded) {
    anchor_ = pose;
    without_progress_s_ = 0.0;
    if (stalled_ && anchor_ && (idle_s_ += dt) >= options_.idle_release_s) {
      stalled_ = false;
      last_escape_s_ = t_s;
      idle_s_ = 0.0;
    }
    return stalled_;
  }
  idle_s_ = 0.0;
  const bool progressed = std::hypot(pose.x_m - anchor_->x_m, pose.y_m - anchor_->y_m) >=
                              options_.progress_distance_m ||
                          std::abs(std::remainder(pose.yaw_rad - anchor_->yaw_rad, 2.0 * M_PI)) >=
                              options_.progress_angle_rad;
  if (progressed) {
    anchor_ = pose;
    without_progress_s_ = 0.0;
    return stalled_;
  }
  without_progress_s_ += dt;
  if (!stalled_ && without_progress_s_ >= options_.stall_timeout_s) {
    stalled_ = true;
    idle_s_ = 0.0;
    ++stall_count_;
    last_stall_s_ = t_s;
    stall_pose_ = pose;
  }
  return stalled_;
}

}  // namespace ctxsar::robot
