#pragma once
/// @file
/// Stall detection from the fed-back pose: "no progress for N seconds while commanding motion".
/// This is the numeric fact the Td/c layer turns into the rule symbol robotStalled (Table 1,
/// "detected by: motion planner").

#include <ctxsar/robot/laser_scan.hpp>     // Pose2D
#include <ctxsar/robot/path_follower.hpp>  // VelocityCommand
#include <optional>

namespace ctxsar::robot {

/// Construction-time options; docs/navigation.md gives the rationale of every default.
struct StallMonitorOptions {
  /// Commanding motion without progress for this long is a stall.
  double stall_timeout_s = 3.0;
  /// Progress = the pose moved at least this far, or turned at least progress_angle_rad, since
  /// the last progress.
  double progress_distance_m = 0.10;
  double progress_angle_rad = 0.3;
  /// A stall ends once the robot is this far from where the stall was declared.
  double escape_distance_m = 0.3;
  /// A stall also ends after this long without commanded motion: a robot that no longer tries
  /// to move is not stalled. Without it a stall could never end once nothing drives the robot
  /// (context.pl turns exploration off while stalled; with no goal left the robot stood still,
  /// "stalled", for the rest of a measured mission). If it is still stuck, the next attempt to
  /// move declares a new stall after stall_timeout_s.
  double idle_release_s = 5.0;
  /// A command is "motion" when |v| or |ω| reaches these.
  double min_commanded_speed_mps = 0.02;
  double min_commanded_jog_radps = 0.05;

  /// Throws ctxsar::LogicError naming the first field that is not positive and finite.
  void validate() const;
};

/// Owned and called by the S loop's thread. Times are simulated (or wall) seconds, increasing.
class StallMonitor {
 public:
  /// Validates the options (throws ctxsar::LogicError).
  explicit StallMonitor(StallMonitorOptions options = {});

  /// Feeds the pose measured at `t_s` and the command in force since the previous call. Returns
  /// stalled(). Throws ctxsar::LogicError on a non-finite pose or time, or time going backwards.
  bool update(const Pose2D& pose, double t_s, const VelocityCommand& commanded);

  /// True from the moment a stall is declared until the robot escapes (or reset()).
  bool stalled() const { return stalled_; }
  /// Time the current (or last) stall was declared.
  std::optional<double> lastStallTime_s() const { return last_stall_s_; }
  /// Time the last stall ended: by escaping, or released after idle_release_s without commanded
  /// motion.
  std::optional<double> lastEscapeTime_s() const { return last_escape_s_; }
  /// Stalls declared since construction or reset().
  int stallCount() const { return stall_count_; }
  /// Seconds commanded motion has gone without progress (0 when not commanding motion).
  double secondsWithoutProgress() const { return without_progress_s_; }
  /// Where the current (or last) stall was declared.
  std::optional<Pose2D> stallPose() const { return stall_pose_; }
  /// Forgets everything (a new mission).
  void reset();

 private:
  StallMonitorOptions options_;
  std::optional<Pose2D> anchor_;  ///< pose at the last progress
  std::optional<double> last_t_;
  double without_progress_s_ = 0.0;
  double idle_s_ = 0.0;  ///< seconds without commanded motion, while stalled
  bool stalled_ = false;
  int stall_count_ = 0;
  std::optional<double> last_stall_s_, last_escape_s_;
  std::optional<Pose2D> stall_pose_;
};

}  // namespace ctxsar::robot
