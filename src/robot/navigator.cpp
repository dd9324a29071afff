#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/navigator.hpp>
#include <string>

namespace ctxsar::robot {
namespace {

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw LogicError(std::string("NavigatorOptions.") + field +
                     " must be positive and finite, got " + std::to_string(value));
}

}  // namespace

std::string_view toString(MotionPlanner planner) {
  return planner == MotionPlanner::Coarse ? "coarsePlanner" : "finePlanner";
}

std::string_view toString(NavStatus status) {
  switch (status) {
    case NavStatus::Idle:
      return "idle";
    case NavStatus::Following:
      return "following";
    case NavStatus::GoalReached:
      return "goal_reached";
    case NavStatus::Stalled:
      return "stalled";
    case NavStatus::PlanFailed:
      return "plan_failed";
  }
  return "unknown";
}

std::string_view toString(Recovery recovery) {
  switch (recovery) {
    case Recovery::None:
      return "none";
    case Recovery::PushReplan:
      return "push_replan";
    case Recovery::BackingUp:
      return "backing_up";
    case Recovery::ShiftedReplan:
      return "shifted_replan";
    case Recovery::Rotating:
      return "rotating";
    case Recovery::Clearing:
      return "clearing";
    case Recovery::Spinning:
      return "spinning";
    case Recovery::RecoveryBackup:
      return "recovery_backup";
  }
  return "unknown";
}

void NavigatorParams::validate() const {
  if (!std::isfinite(max_speed_mps) || max_speed_mps <= 0.0)
    throw LogicError("NavigatorParams.max_speed_mps must be positive and finite, got " +
                     std::to_string(max_speed_mps));
  if (!std::isfinite(max_jog_radps) || max_jog_radps <= 0.0)
    throw LogicError("NavigatorParams.max_jog_radps must be positive and finite, got " +
                     std::to_string(max_jog_radps));
}

void NavigatorOptions::validate() const {
  coarse.validate();
  fine.validate();
  follower.validate();
  stall.validate();
  requirePositive(replan_retry_period_s, "replan_retry_period_s");
  requirePositive(stall_rotate_rad, "stall_rotate_rad");
  requirePositive(rotate_timeout_s, "rotate_timeout_s");
  requirePositive(recovery_period_s, "recovery_period_s");
  requirePositive(backup_distance_m, "backup_distance_m");
  requirePositive(backup_speed_mps, "backup_speed_mps");
  requirePositive(backup_timeout_s, "backup_timeout_s");
  requirePositive(recovery_shift_m, "recovery_shift_m");
  requirePositive(stall_obstacle_radius_m, "stall_obstacle_radius_m");
  if (recovery_after_failures < 0)
    throw LogicError("NavigatorOptions.recovery_after_failures must be >= 0, got " +
                     std::to_string(recovery_after_failures));
  requirePositive(failure_radius_m, "failure_radius_m");
  requirePositive(clear_radius_m, "clear_radius_m");
  requirePositive(spin_rad, "spin_rad");
  requirePositive(spin_speed_radps, "spin_speed_radps");
}

Navigator::Navigator(NavigatorOptions options)
    : Navigator(options, std::make_unique<OmplPlanner>(options.coarse),
                std::make_unique<OmplPlanner>(options.fine)) {}

Navigator::Navigator(NavigatorOptions options, std::unique_ptr<PathPlanner> coarse,
                     std::unique_ptr<PathPlanner> fine)
    : options_((options.validate(), options)),
      coarse_(std::move(coarse)),
      fine_(std::move(fine)),
      follower_(options_.follower),
      stall_(options_.stall),
      rng_(options_.seed) {
  if (!coarse_ || !fine_)
    throw LogicError("Navigator: the coarse and fine planners must not be null");
}

void Navigator::setParams(const NavigatorParams& params) {
  params.validate();
  const bool changed = params.motion_planner != params_.motion_planner;
  params_ = params;
  if (!changed) return;
  // The current path (and any manoeuvre) belongs to the other setup.
  phase_ = Phase::Normal;
  rotate_after_backup_ = false;
  shifted_plan_pending_ = false;
  if (goal_ && !follower_.goalReached()) {
    need_plan_ = true;
    plan_failed_ = false;
  }
}

void Navigator::setGoal(const Waypoint& goal) {
  if (!std::isfinite(goal.x_m) || !std::isfinite(goal.y_m))
    throw LogicError("Navigator::setGoal: goal must be finite");
  goal_ = goal;
  follower_.clear();
  path_planner_.reset();
  need_plan_ = true;
  plan_failed_ = false;
  if (!inFailureRecovery()) phase_ = Phase::Normal;  // the robot's spot, not the goal, is wrong
  shifted_plan_pending_ = false;
}

void Navigator::cancel() {
  goal_.reset();
  follower_.clear();
  path_planner_.reset();
  need_plan_ = false;
  plan_failed_ = false;
  if (!inFailureRecovery()) phase_ = Phase::Normal;
  shifted_plan_pending_ = false;
}

void Navigator::noteFailure(const Pose2D& pose, PlanStatus status, double t_s) {
  (void)t_s;
  if (status != PlanStatus::NoPathFound && status != PlanStatus::StartInCollision &&
      status != PlanStatus::StartOffMap)
    return;  // the goal's problem: the owner picks another
  if (failures_in_row_ == 0 ||
      std::hypot(pose.x_m - failures_from_.x_m, pose.y_m - failures_from_.y_m) >
          options_.failure_radius_m) {
    failures_in_row_ = 0;
    failures_from_ = {pose.x_m, pose.y_m};
  }
  ++failures_in_row_;
  if (options_.recovery_after_failures == 0 ||
      failures_in_row_ < options_.recovery_after_failures || phase_ != Phase::Normal)
    return;
  failures_in_row_ = 0;
  ++stats_.recoveries;
  // Clear: the stall spots remembered around the robot may be what walls it in.
  std::erase_if(stall_obstacles_, [&](const Waypoint& o) {
    return std::hypot(o.x_m - pose.x_m, o.y_m - pose.y_m) <= options_.clear_radius_m;
  });
  recovery_clear_pending_ = true;
  phase_ = Phase::Spinning;
  spun_rad_ = 0.0;
  last_yaw_ = pose.yaw_rad;
  backup_start_s_ = t_s;
  shifted_plan_pending_ = false;
}

std::optional<NavigatorOutput> Navigator::recoveryStep(const Pose2D& pose, double t_s,
                                                       bool stalled) {
  NavigatorOutput out;
  if (recovery_clear_pending_) {
    recovery_clear_pending_ = false;
    out.clear_around_m = options_.clear_radius_m;
  }
  if (phase_ == Phase::Spinning) {
    spun_rad_ += std::abs(std::remainder(pose.yaw_rad - last_yaw_, 2.0 * M_PI));
    last_yaw_ = pose.yaw_rad;
    const double speed = std::min(options_.spin_speed_radps, params_.max_jog_radps);
    const double timeout = 1.5 * options_.spin_rad / speed + 2.0;
    if (spun_rad_ < options_.spin_rad && t_s - backup_start_s_ < timeout && !stalled) {
      out.command = {0.0, speed};
      out.recovery = out.clear_around_m > 0.0 ? Recovery::Clearing : Recovery::Spinning;
      out.status = NavStatus::Following;
      return out;
    }
    phase_ = Phase::RecoveryBackup;
    backup_start_ = pose;
    backup_start_s_ = t_s;
  }
  if (phase_ == Phase::RecoveryBackup) {
    const double moved = std::hypot(pose.x_m - backup_start_.x_m, pose.y_m - backup_start_.y_m);
    if (moved < options_.backup_distance_m && t_s - backup_start_s_ < options_.backup_timeout_s &&
        !stalled) {
      out.command = {-std::min(options_.backup_speed_mps, params_.max_speed_mps), 0.0};
      out.recovery = Recovery::RecoveryBackup;
      out.status = NavStatus::Following;
      return out;
    }
    phase_ = Phase::Normal;
    if (goal_) {
      need_plan_ = true;  // at once: the recovery was for this
      plan_failed_ = false;
    }
  }
  return std::nullopt;
}

const OmplPlannerOptions& Navigator::setupOptions() const {
  const MotionPlanner setup = path_planner_.value_or(params_.motion_planner);
  return setup == MotionPlanner::Fine ? options_.fine : options_.coarse;
}

bool Navigator::nearStallObstacle(double x_m, double y_m) const {
  // Squared distances settle all but the points within a nanometre of the radius: the same
  // answer as std::hypot alone, which was half the cost of path checks in the 300 s seed-1
  // mission.
  const double r = options_.stall_obstacle_radius_m;
  const double outside2 = (r + 1e-9) * (r + 1e-9);
  for (const auto& o : stall_obstacles_) {
    const double dx = x_m - o.x_m, dy = y_m - o.y_m, d2 = dx * dx + dy * dy;
    if (d2 > outside2) continue;
    if (std::hypot(dx, dy) <= r) return true;
  }
  return false;
}

NavigatorOutput Navigator::finish(NavigatorOutput out) {
  out.plan_status = last_plan_status_;
  last_cmd_ = out.command;
  last_ = out;
  return out;
}

bool Navigator::pathBlocked(const Pose2D& pose, const world::OccupancyGrid& map,
                            const CriticalQuery& is_critical) const {
  const auto remaining = follower_.remainingPath();
  if (remaining.empty()) return false;
  const auto& g = map.geometry;
  const double res = g.resolution_m;
  const auto& setup = setupOptions();
  // The planner keeps cell-centre clearance >= radius; a point can sit ~0.2 cells closer than its
  // cell's centre, so the check uses one cell less to never reject a path it just produced.
  const double radius = std::max(0.0, setup.robot_radius_m - res);
  const bool use_stall_memory = path_planner_ == MotionPlanner::Fine;
  // Distances compared squared (glibc's hypot was most of this check's cost).
  const double radius2 = radius * radius;
  const double stand2 = setup.robot_radius_m * setup.robot_radius_m;
  auto footprint_hits = [&](double px, double py) {
    const int ix0 = static_cast<int>(std::floor((px - radius - g.origin_x_m) / res));
    const int ix1 = static_cast<int>(std::floor((px + radius - g.origin_x_m) / res));
    const int iy0 = static_cast<int>(std::floor((py - radius - g.origin_y_m) / res));
    const int iy1 = static_cast<int>(std::floor((py + radius - g.origin_y_m) / res));
    for (int iy = std::max(0, iy0); iy <= std::min(g.height - 1, iy1); ++iy)
      for (int ix = std::max(0, ix0); ix <= std::min(g.width - 1, ix1); ++ix) {
        const double cx = g.origin_x_m + (ix + 0.5) * res, cy = g.origin_y_m + (iy + 0.5) * res;
        if ((cx - px) * (cx - px) + (cy - py) * (cy - py) > radius2) continue;
        const int v = map.data[static_cast<std::size_t>(iy) * g.width + ix];
        if (v < 0 ? !setup.cells.unknown_is_free : v >= setup.cells.occupied_threshold) return true;
        if (is_critical && is_critical(cx, cy)) return true;
        if (use_stall_memory && nearStallObstacle(cx, cy)) return true;
      }
    return false;
  };
  Waypoint a{pose.x_m, pose.y_m};
  for (const auto& b : remaining) {
    const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const int n = std::max(1, static_cast<int>(std::ceil(length / (0.5 * res))));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double px = a.x_m + t * (b.x_m - a.x_m), py = a.y_m + t * (b.y_m - a.y_m);
      if ((px - pose.x_m) * (px - pose.x_m) + (py - pose.y_m) * (py - pose.y_m) < stand2)
        continue;  // where it stands
      if (footprint_hits(px, py)) return true;
    }
    a = b;
  }
  return false;
}

bool Navigator::tryPlan(const Pose2D& pose, const world::OccupancyGrid& map,
                        const CriticalQuery& is_critical, bool shifted, bool same_seed,
                        NavigatorOutput& out) {
  const bool fine = params_.motion_planner == MotionPlanner::Fine;
  const PathPlanner& planner = fine ? *fine_ : *coarse_;
  CriticalQuery query = is_critical;
  if (fine && !stall_obstacles_.empty())
    query = [this, &is_critical](double x, double y) {
      return (is_critical && is_critical(x, y)) || nearStallObstacle(x, y);
    };

  // Candidate starts: where the robot is, or (fine) sideways-shifted starts.
  const double s = options_.recovery_shift_m;
  const double lx = -std::sin(pose.yaw_rad), ly = std::cos(pose.yaw_rad);  // robot's left
  const Pose2D left{pose.x_m + s * lx, pose.y_m + s * ly, pose.yaw_rad};
  const Pose2D right{pose.x_m - s * lx, pose.y_m - s * ly, pose.yaw_rad};
  std::vector<Pose2D> starts;
  if (shifted) {
    starts = shift_sign_ > 0 ? std::vector<Pose2D>{left, right, pose}
                             : std::vector<Pose2D>{right, left, pose};
    shift_sign_ = -shift_sign_;
  } else {
    starts = {pose, left, right};
  }

  const auto previous_path = follower_.path();
  const auto previous_setup = path_planner_;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    PlanRequest request;
    request.start = starts[i];
    request.goal = *goal_;
    request.is_critical = query;
    // A push-replan reuses the previous seed: the same choices on the same map, the same way.
    request.seed = same_seed && i == 0 ? last_seed_ : rng_();
    last_seed_ = request.seed;
    PlanResult result = planner.plan(map, request);
    last_plan_status_ = result.status;
    ++stats_.plans;
    stats_.iterations += result.iterations;
    if (result.status != PlanStatus::Solved) ++stats_.plans_failed;
    ++stats_.by_status.at(static_cast<std::size_t>(result.status));
    if (result.status == PlanStatus::Solved) {
      std::vector<Waypoint> path = std::move(result.path);
      const bool moved_start = starts[i].x_m != pose.x_m || starts[i].y_m != pose.y_m;
      if (moved_start) path.insert(path.begin(), Waypoint{pose.x_m, pose.y_m});
      follower_.setPath(path);
      path_planner_ = params_.motion_planner;
      // The leg from the robot to a shifted start is not the planner's: check it like a path.
      if (moved_start && pathBlocked(pose, map, query)) {
        follower_.setPath(previous_path);
        path_planner_ = previous_setup;
        continue;
      }
      out.replanned = true;
      failures_in_row_ = 0;
      return true;
    }
    // Only the fine setup manoeuvres: it tries shifted starts when the robot's own is in collision.
    if (!shifted && !(fine && result.status == PlanStatus::StartInCollision)) break;
  }
  noteFailure(pose, last_plan_status_, last_plan_attempt_s_);
  return false;
}

NavigatorOutput Navigator::update(const Pose2D& pose, double t_s, const world::OccupancyGrid& map,
                                  const CriticalQuery& is_critical) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad) ||
      !std::isfinite(t_s))
    throw LogicError("Navigator::update: pose and time must be finite");
  NavigatorOutput out;
  const bool stalled = stall_.update(pose, t_s, last_cmd_);  // the command in force until now
  const bool new_stall = stalled && !was_stalled_;
  was_stalled_ = stalled;
  if (!stalled) fine_recoveries_in_stall_ = coarse_recoveries_in_stall_ = 0;

  if (inFailureRecovery()) {
    if (auto step = recoveryStep(pose, t_s, stalled)) {
      if (stalled) step->status = NavStatus::Stalled;
      return finish(*step);
    }
  }

  if (!goal_) {
    out.status = stalled ? NavStatus::Stalled : NavStatus::Idle;
    return finish(out);
  }
  if (follower_.goalReached() && !need_plan_) {
    out.status = NavStatus::GoalReached;
    return finish(out);
  }

  // Stall recovery: what the current MOTION_PLANNER does about it.
  if (stalled) {
    if (params_.motion_planner == MotionPlanner::Coarse && options_.stall_recovery) {
      // The progress checker's recovery: back up, turn, replan from a shifted start.
      if (phase_ == Phase::Normal && !shifted_plan_pending_ &&
          (coarse_recoveries_in_stall_ == 0 ||
           t_s - last_coarse_recovery_s_ >= options_.recovery_period_s)) {
        // Its own count: a switch to the fine setup mid-stall starts the fine manoeuvre at once.
        ++coarse_recoveries_in_stall_;
        last_coarse_recovery_s_ = t_s;
        phase_ = Phase::BackingUp;
        rotate_after_backup_ = true;
        backup_start_ = pose;
        backup_start_s_ = t_s;
      }
    } else if (params_.motion_planner == MotionPlanner::Coarse) {
      if (new_stall || t_s - last_push_s_ >= options_.recovery_period_s) {
        last_push_s_ = t_s;
        need_plan_ = true;  // the same map and setup: the same way, pushing into what stalled it
        plan_failed_ = false;
        out.recovery = Recovery::PushReplan;
      }
    } else if (phase_ == Phase::Normal && !shifted_plan_pending_ &&
               (fine_recoveries_in_stall_ == 0 ||
                t_s - last_fine_recovery_s_ >= options_.recovery_period_s)) {
      ++fine_recoveries_in_stall_;
      last_fine_recovery_s_ = t_s;
      const double dir = last_cmd_.v_mps < 0.0 ? -1.0 : 1.0;
      const double d = options_.fine.robot_radius_m + options_.stall_obstacle_radius_m;
      stall_obstacles_.push_back({pose.x_m + dir * d * std::cos(pose.yaw_rad),
                                  pose.y_m + dir * d * std::sin(pose.yaw_rad)});
      if (stall_obstacles_.size() > options_.max_stall_obstacles)
        stall_obstacles_.erase(
            stall_obstacles_.begin(),
            stall_obstacles_.begin() + static_cast<std::ptrdiff_t>(stall_obstacles_.size() -
                                                                   options_.max_stall_obstacles));
      phase_ = Phase::BackingUp;
      rotate_after_backup_ = false;
      backup_start_ = pose;
      backup_start_s_ = t_s;
    }
  }

  if (phase_ == Phase::BackingUp) {
    const double moved = std::hypot(pose.x_m - backup_start_.x_m, pose.y_m - backup_start_.y_m);
    if (moved >= options_.backup_distance_m || t_s - backup_start_s_ >= options_.backup_timeout_s) {
      if (rotate_after_backup_) {
        phase_ = Phase::Rotating;
        rotate_after_backup_ = false;
        rotate_sign_ = -rotate_sign_;
        rotated_rad_ = 0.0;
        rotate_start_s_ = t_s;
        last_yaw_ = pose.yaw_rad;
      } else {
        phase_ = Phase::Normal;
        shifted_plan_pending_ = true;
      }
    } else {
      out.command = {-std::min(options_.backup_speed_mps, params_.max_speed_mps), 0.0};
      out.recovery = Recovery::BackingUp;
      out.status = stalled ? NavStatus::Stalled : NavStatus::Following;
      return finish(out);
    }
  }

  if (phase_ == Phase::Rotating) {
    rotated_rad_ += std::fabs(std::remainder(pose.yaw_rad - last_yaw_, 2.0 * M_PI));
    last_yaw_ = pose.yaw_rad;
    if (rotated_rad_ >= options_.stall_rotate_rad ||
        t_s - rotate_start_s_ >= options_.rotate_timeout_s) {
      phase_ = Phase::Normal;
      shifted_plan_pending_ = true;
    } else {
      out.command = {0.0, rotate_sign_ * std::min(options_.spin_speed_radps, params_.max_jog_radps)};
      out.recovery = Recovery::Rotating;
      out.status = stalled ? NavStatus::Stalled : NavStatus::Following;
      return finish(out);
    }
  }

  if (shifted_plan_pending_) {
    shifted_plan_pending_ = false;
    out.recovery = Recovery::ShiftedReplan;
    last_plan_attempt_s_ = t_s;
    if (tryPlan(pose, map, is_critical, /*shifted=*/true, /*same_seed=*/false, out)) {
      need_plan_ = false;
      plan_failed_ = false;
    } else {
      need_plan_ = true;
      plan_failed_ = true;
      follower_.clear();
    }
  } else if (!need_plan_ && follower_.hasPath() && pathBlocked(pose, map, is_critical)) {
    need_plan_ = true;  // the map changed under the path
    plan_failed_ = false;
  }

  if (need_plan_ &&
      (!plan_failed_ || t_s - last_plan_attempt_s_ >= options_.replan_retry_period_s)) {
    last_plan_attempt_s_ = t_s;
    const bool push = out.recovery == Recovery::PushReplan;
    if (tryPlan(pose, map, is_critical, /*shifted=*/false, /*same_seed=*/push, out)) {
      need_plan_ = false;
      plan_failed_ = false;
    } else {
      plan_failed_ = true;
      follower_.clear();
    }
  }
  if (need_plan_ && plan_failed_) {
    out.status = NavStatus::PlanFailed;
    return finish(out);
  }

  out.command = follower_.update(pose, params_.max_speed_mps, params_.max_jog_radps);
  if (follower_.goalReached())
    out.status = NavStatus::GoalReached;
  else
    out.status = stalled ? NavStatus::Stalled : NavStatus::Following;
  return finish(out);
}

}  // namespace ctxsar::robot
