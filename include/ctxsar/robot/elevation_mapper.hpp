#pragma once
/// @file
/// The robot's elevation mapper (the paper's "elevation mapper" S module, tilted laser): the
/// tilted laser's 3-D points go into an OctoMap (octomap::OcTree, kept behind a pimpl), and a
/// corridor ahead of the robot is read back as a ground profile to detect small ramps, big
/// ramps, holes and stairs. Holes and stairs are marked in a sparse 2-D layer of critical cells
/// that the frontier explorer and the planner ask about. docs/elevation.md gives the method and
/// the rationale of every constant.
///
/// Frames: everything is in the world frame (metres, x right, y up, z up; the heading is
/// counter-clockwise from +x), the same frame as the 2-D grids.

#include <cstddef>
#include <ctxsar/robot/laser_scan.hpp>
#include <memory>
#include <utility>
#include <vector>

namespace ctxsar::robot {

/// A point in the world frame, metres.
struct Point3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  friend bool operator==(const Point3&, const Point3&) = default;
};

/// One sweep of the tilted laser, already transformed into the world frame by the robot.
struct TiltedScanCloud {
  Point3 sensor_origin;      ///< where the laser was (world frame) when the sweep was taken
  std::vector<Point3> hits;  ///< beam returns (world frame): occupied endpoints
  /// For beams with no return: the point at max range along the beam (world frame). Used only
  /// to clear free space (a point at max range must never be marked occupied: NOTES-deps.md).
  std::vector<Point3> no_returns;
};

/// How a sweep is written into the OcTree (docs/elevation.md measures both).
enum class ElevationRayMode {
  kEndpointsOnly,  ///< hits only: one occupied update per return, no free space
  kShortRays,      ///< the last short_ray_m of every beam is cleared, then the hit is set
};

/// Construction-time options; docs/elevation.md gives the rationale of every default.
struct ElevationMapperOptions {
  double resolution_m = 0.1;  ///< OcTree voxel edge, also the critical layer's cell size
  ElevationRayMode ray_mode = ElevationRayMode::kShortRays;
  double short_ray_m = 1.5;            ///< kShortRays: length of the cleared tail of each beam
  double prob_hit = 0.7;               ///< OcTree hit probability, in (0.5, 1)
  double prob_miss = 0.4;              ///< OcTree miss probability, in (0, 0.5)
  double sensor_height_m = 0.5;        ///< laser height above the floor the robot stands on
  double corridor_start_m = 0.0;       ///< corridor starts this far ahead of the robot's centre
  double lookahead_m = 2.0;            ///< corridor ends this far ahead of the robot's centre
  double corridor_half_width_m = 0.4;  ///< half the corridor's width (about the robot's)
  double slope_window_m = 0.6;         ///< length over which a slope is fitted
  double small_ramp_slope_deg = 5.0;   ///< slope >= this → small ramp
  double big_ramp_slope_deg = 15.0;    ///< slope >= this → big ramp
  double step_small_m = 0.05;          ///< height change within step_max_width_m >= this → a step
  double step_big_m = 0.15;            ///< step >= this → big ramp (smaller steps → small ramp)
  double step_max_width_m = 0.3;       ///< a rise spread over more than this is a slope, not a step
  double hole_depth_m = 0.2;           ///< ground this far below the floor is a hole
  double hole_min_size_m = 0.3;        ///< a hole must span this along and across (a wheel)
  /// A column with no ground but free space seen this far below the floor is missing ground.
  double hole_free_margin_m = 0.1;
  double max_ground_rise_m = 0.6;        ///< occupied voxels higher above the floor are not ground
  double ground_search_depth_m = 1.0;    ///< how far below the floor ground is looked for
  double min_known_lane_fraction = 0.5;  ///< a profile bin needs this share of its lanes known
  int stairs_min_steps = 2;  ///< this many steps in the corridor, same direction → stairs
  /// Integration throttle: a sweep whose sensor origin moved less than min_travel_m and whose
  /// heading (the mean horizontal beam direction) turned less than min_turn_rad since the last
  /// integrated sweep sees the same voxels again and is skipped, at most max_skipped_sweeps
  /// times in a row (0: every sweep is integrated).
  double min_travel_m = 0.1;
  double min_turn_rad = 0.035;  ///< 2°
  int max_skipped_sweeps = 9;   ///< a standing robot still integrates every 10th sweep
  /// Computation only: true updates voxels with OcTree::updateNode (inner nodes refreshed, equal
  /// siblings pruned: the reference); false (the default) updates the leaves alone, which gives
  /// every voxel the same value, hence the same detections, in a larger tree (docs/elevation.md).
  bool eager_octree = false;
};

/// The module's switch (Table 2, module "mapper": `elevation_mapper`), set each context cycle.
struct ElevationMapperParams {
  bool enabled = true;  ///< false: sweeps are not integrated and nothing is detected
};

/// What the corridor ahead holds. small_ramp and big_ramp are exclusive: small_ramp means the
/// worst slope or step ahead is small. The measured figures are 0 when nothing was measured.
struct ElevationDetections {
  bool small_ramp = false;
  bool big_ramp = false;
  bool hole_ahead = false;
  bool stairs = false;         ///< repeated steps (also big or small ramp by their height)
  double max_slope_deg = 0.0;  ///< steepest fitted slope, degrees (up or down)
  double max_step_m = 0.0;     ///< largest step, metres (up or down)
  std::size_t known_bins = 0;  ///< profile bins along the corridor with a ground height
  friend bool operator==(const ElevationDetections&, const ElevationDetections&) = default;
};

/// Owned and called by the S loop's thread. const member functions may be called concurrently
/// with each other (the planner's and explorer's queries) but not with integrate() or
/// detectAhead(). Deterministic: the same calls give the same map and detections.
class ElevationMapper {
 public:
  /// Throws ctxsar::LogicError naming the field when an option is non-finite or out of range.
  explicit ElevationMapper(ElevationMapperOptions options = {});
  ~ElevationMapper();
  ElevationMapper(ElevationMapper&&) noexcept;
  ElevationMapper& operator=(ElevationMapper&&) noexcept;
  ElevationMapper(const ElevationMapper&) = delete;
  ElevationMapper& operator=(const ElevationMapper&) = delete;

  void setParams(const ElevationMapperParams& params) { params_ = params; }
  const ElevationMapperParams& params() const { return params_; }
  const ElevationMapperOptions& options() const { return options_; }

  /// Writes one sweep into the OcTree. Returns true when it did; false, changing nothing, when
  /// disabled or when the throttle skipped the sweep (taken from where the last integrated one
  /// was, see ElevationMapperOptions::min_travel_m): nothing new to read, so detectAhead()
  /// need not run again. Throws ctxsar::InputError naming the point when a coordinate is not
  /// finite or outside the OcTree's range (about ±3276 m at 0.1 m).
  bool integrate(const TiltedScanCloud& cloud);

  /// Reads the corridor ahead of `robot_pose` (world frame; the floor is taken at
  /// `sensor_z_m - sensor_height_m`), stores and returns the detections, and marks the holes and
  /// stairs found as critical cells (marks stay until clear()). When disabled, returns all-false
  /// detections and marks nothing. Throws ctxsar::InputError when the pose is not finite.
  const ElevationDetections& detectAhead(const Pose2D& robot_pose, double sensor_z_m);

  /// The detections of the last detectAhead() (all false before the first, or when disabled).
  const ElevationDetections& detections() const { return detections_; }

  /// True when the resolution_m cell holding world point (x, y) is marked critical.
  bool isCritical(double x_m, double y_m) const;
  /// Centres of the critical cells within radius_m of (x, y), world frame, sorted by (x, y).
  std::vector<std::pair<double, double>> criticalNear(double x_m, double y_m,
                                                      double radius_m) const;
  std::size_t criticalCount() const;

  /// Ground height (world z, metres) the OcTree holds in the column of (x, y), searched from
  /// floor_z_m + max_ground_rise_m down to floor_z_m - ground_search_depth_m; false if none.
  bool groundHeight(double x_m, double y_m, double floor_z_m, double& z_m) const;
  /// Leaf nodes in the OcTree (a size figure for logs and benchmarks).
  std::size_t octreeLeafCount() const;
  /// Forgets the OcTree, the critical cells and the detections.
  void clear();

 private:
  struct Impl;
  void markCritical(double x_m, double y_m);
  ElevationMapperOptions options_;
  ElevationMapperParams params_;
  ElevationDetections detections_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxsar::robot
