#pragma once
/// @file
/// The mapper's scan matcher: corrects odometry drift by point-to-line ICP of the horizontal
/// laser's scan against a local map made of the last keyframe scans (docs/mapping.md §2).

#include <array>
#include <cstddef>
#include <ctxsar/robot/laser_scan.hpp>
#include <memory>
#include <optional>

namespace ctxsar::robot {

/// Construction-time options; docs/mapping.md gives the rationale of every default.
struct ScanMatcherOptions {
  int max_iterations = 30;                        ///< Gauss-Newton iterations per match
  double convergence_translation_m = 1e-3;        ///< stop when an update moves less than this ...
  double convergence_rotation_rad = 1e-3;         ///< ... and turns less than this
  double max_correspondence_distance_m = 0.5;     ///< outlier rejection: farther pairs are dropped
  double final_correspondence_distance_m = 0.15;  ///< the gate shrinks to this once close
  int min_correspondences = 30;                   ///< fewer inliers → not converged
  double min_inlier_ratio = 0.3;  ///< inliers / usable beams below this → not converged
  double max_correction_translation_m = 1.0;  ///< a larger jump from the prediction is rejected
  double max_correction_rotation_rad = 0.35;  ///< (20°) likewise for heading
  /// A direction of the normal matrix whose eigenvalue, per correspondence and with heading
  /// scaled by the mean range, is below this is degenerate (corridor): not corrected.
  double degeneracy_eigenvalue = 0.02;
  double keyframe_translation_m = 0.5;  ///< a new keyframe after moving this far ...
  double keyframe_rotation_rad = 0.26;  ///< ... or turning this much (15°)
  int max_keyframes = 8;                ///< the local map's size, oldest dropped first
  double normal_neighbour_max_m = 0.3;  ///< beam neighbours farther apart give no line
  /// A match runs only once odometry moved this far, or turned match_rotation_rad, since the
  /// last match (or attempt): odometry drifts only with motion, and at 10 Hz consecutive scans
  /// of a slow robot overlap almost entirely. 0 matches every scan. Keep it below the stall
  /// monitor's progress distance (StallMonitorOptions::progress_distance_m, 0.1 m): between
  /// matches the pose follows odometry, and a stalled robot's spinning wheels would otherwise
  /// look like progress.
  double match_translation_m = 0.08;
  double match_rotation_rad = 0.08;
  /// Computation only: true reads every point within the gate for each nearest-neighbour query
  /// (the reference); false (the default) reads the query's own cell first and then only the
  /// cells that could still hold a nearer point, with the same answers, ties included.
  bool exhaustive_nearest = false;
};

/// Table 2's `scan_match` switch, set by the context layer.
struct ScanMatcherParams {
  bool scan_match = true;  ///< false: the odometry pose passes through, the local map is frozen
};

/// Why a match ended.
enum class ScanMatchStatus {
  Converged,           ///< the update fell under the convergence thresholds
  MaxIterations,       ///< still moving after max_iterations (pose used, flagged)
  Disabled,            ///< scan_match off: odometry passed through
  NoReference,         ///< first scan: nothing to match against yet (becomes the reference)
  NotEnoughPoints,     ///< too few returns or inliers (e.g. an all-NaN scan); pose unchanged
  CorrectionTooLarge,  ///< the result jumped beyond max_correction_*; pose unchanged
  Skipped,  ///< odometry moved less than match_* since the last match: the last correction holds
};

/// The outcome of one match.
struct ScanMatchResult {
  Pose2D pose;  ///< corrected robot pose, world frame (the prediction when not accepted)
  ScanMatchStatus status = ScanMatchStatus::NotEnoughPoints;
  bool accepted = false;    ///< pose comes from the match (Converged or MaxIterations)
  bool degenerate = false;  ///< some direction was unobservable and kept from the prediction
  int iterations = 0;
  std::size_t correspondences = 0;  ///< inlier pairs at the last iteration
  double inlier_ratio = 0.0;        ///< inliers / usable beams, the fitness score in [0, 1]
  double rms_residual_m = 0.0;      ///< RMS point-to-line distance of the inliers
  /// Covariance of (x, y, yaw), row-major, m² / m·rad / rad²: σ² H⁻¹ with σ² the residual
  /// variance; degenerate directions get 1e6. All zero when not accepted.
  std::array<double, 9> covariance{};
};

/// Not thread-safe: owned and called by the S loop's thread.
class ScanMatcher {
 public:
  /// Throws ctxsar::LogicError naming the field when an option is non-finite or out of range.
  explicit ScanMatcher(ScanMatcherOptions options = {});
  ~ScanMatcher();
  ScanMatcher(ScanMatcher&&) noexcept;
  ScanMatcher& operator=(ScanMatcher&&) noexcept;

  void setParams(const ScanMatcherParams& params) { params_ = params; }
  const ScanMatcherParams& params() const { return params_; }

  /// One step of the S loop. `odometry_pose` is the robot's pose as integrated by odometry
  /// (odom frame). The prediction is the last map←odom correction applied to it; with
  /// scan_match on, the scan is aligned from the prediction against the local map, an
  /// accepted result updates the correction, and the scan becomes a keyframe when the robot
  /// moved enough. With scan_match off the prediction passes through and nothing is learnt.
  /// Throws ctxsar::InputError when the scan fails LaserScan::valid() or the pose is not finite.
  ScanMatchResult update(const LaserScan& scan, const Pose2D& odometry_pose);

  /// Aligns a scan against the current local map from `initial_guess` (world frame) without
  /// changing any state. Status NoReference when the local map is empty.
  ScanMatchResult align(const LaserScan& scan, const Pose2D& initial_guess) const;

  /// Adds a scan taken at `pose` (world frame) to the local map as a keyframe.
  void addKeyframe(const LaserScan& scan, const Pose2D& pose);

  /// The current map←odom correction (identity until a match is accepted).
  const Pose2D& correction() const { return correction_; }
  std::size_t keyframeCount() const;
  /// Forgets the local map and the correction.
  void reset();

 private:
  struct LocalMap;
  ScanMatcherOptions options_;
  ScanMatcherParams params_;
  Pose2D correction_;
  Pose2D last_keyframe_pose_;
  std::optional<Pose2D> last_match_odometry_;  ///< odometry at the last match attempt
  std::unique_ptr<LocalMap> map_;
};

}  // namespace ctxsar::robot
