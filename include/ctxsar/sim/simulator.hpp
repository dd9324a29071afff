#pragma once
/// @file
/// The simulator's physics and sensors (DESIGN §4): a differential-drive robot on a World,
/// stepped at a fixed dt, with a horizontal laser, a tilted laser, a victim sensor, photos, a
/// battery, radio range, and hazards that act through physics only (stalls, holes, big ramps).
/// docs/simulation.md gives every model and the rationale of every constant.
///
/// Frames: world frame of the World (metres, x right, y up, z up, yaw counter-clockwise from +x).
/// The simulator never knows which rules run: it only sees (v, ω) commands and photo requests.

#include <cstdint>
#include <ctxsar/robot/laser_scan.hpp>
#include <ctxsar/sim/photo_model.hpp>
#include <ctxsar/sim/sim_event.hpp>
#include <ctxsar/sim/world.hpp>
#include <memory>
#include <optional>
#include <vector>

namespace ctxsar::sim {

/// A point in the world frame, metres.
struct Point3d {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  friend bool operator==(const Point3d&, const Point3d&) = default;
};

/// One sweep of the tilted laser in the world frame (the shape the elevation mapper takes).
struct TiltedSweep {
  Point3d sensor_origin;            ///< the laser's position when the sweep was taken
  std::vector<Point3d> hits;        ///< beam returns (ground, ramps, walls)
  std::vector<Point3d> no_returns;  ///< for beams without a return: the point at max range
  friend bool operator==(const TiltedSweep&, const TiltedSweep&) = default;
};

/// A possible victim seen by the victim sensor. A true victim keeps its World id (0-based,
/// stable over the mission); every false positive gets a fresh id >= the number of victims.
struct VictimDetection {
  int id = 0;
  double x_m = 0.0;  ///< noisy position, world frame
  double y_m = 0.0;
  double z_m = 0.0;  ///< noisy height above the ground
  friend bool operator==(const VictimDetection&, const VictimDetection&) = default;
};

/// A differential-drive command in the robot frame; clamped to the robot's limits.
struct SimCommand {
  double v_mps = 0.0;        ///< forward speed (negative: backwards)
  double omega_radps = 0.0;  ///< yaw rate, counter-clockwise positive
};

/// Why the mission ended.
enum class Fate {
  kAlive,         ///< still running
  kFellInHole,    ///< the robot's centre entered a hole
  kRolledOver,    ///< the body tipped past its stability limit (docs/simulation.md, "Roll-over")
  kStallTimeout,  ///< a stall not escaped within stall_unsolvable_after_s
};

/// A stall of the true robot: [start_s, end_s), end_s empty while it lasts.
struct StallInterval {
  double start_s = 0.0;
  std::optional<double> end_s;
  friend bool operator==(const StallInterval&, const StallInterval&) = default;
};

/// What one step produced. The scan and sweep are empty once the mission has ended, and while a
/// sensor_dropout silences them (no scan arrives: scan.ranges_m is empty).
struct StepOutput {
  double time_s = 0.0;    ///< simulated time at the end of the step
  robot::LaserScan scan;  ///< horizontal laser, sensor frame (mounted at the robot's centre)
  TiltedSweep tilted;     ///< tilted laser, world frame
  bool victim_sensor_ran = false;           ///< the victim sensor runs every victim_period_s
  std::vector<VictimDetection> detections;  ///< when it ran
  bool collided = false;                    ///< translation was stopped by a wall this step
  /// Field by field, the scan's ranges bit for bit (a no-return is +inf, never NaN).
  friend bool operator==(const StepOutput& a, const StepOutput& b);
};

/// The result of a photo request.
struct PhotoResult {
  bool shows_victim = false;    ///< the operator sees a victim (never for a false positive)
  double probability = 0.0;     ///< the success probability that was drawn against
  int distinct_viewpoints = 0;  ///< of this target so far, this photo included
  double distance_m = 0.0;      ///< robot centre to the target's true position (horizontal)
  bool in_view = false;         ///< within photo_max_range_m and in line of sight (else p = 0)
};

/// Every constant of the simulator, units in the names. docs/simulation.md gives the rationale.
struct SimOptions {
  // Stepping and robot body.
  double dt_s = 0.1;             ///< fixed step (10 Hz), in [0.01, 0.2]
  double robot_radius_m = 0.3;   ///< circular footprint
  double max_speed_mps = 1.5;    ///< |v| is clamped to this
  double max_omega_radps = 2.0;  ///< |ω| is clamped to this
  // Stability of a P3-AT-class base (docs/simulation.md, "Roll-over").
  double track_width_m = 0.40;     ///< between the left and right wheels' contact lines
  double wheelbase_m = 0.27;       ///< between the front and rear axles
  double com_height_m = 0.25;      ///< centre of mass above the ground, sensors and payload on
  double body_gyration_m = 0.165;  ///< radius of gyration about the centre of mass
  // Slip and odometry.
  double slip_max_fraction = 0.3;  ///< on roughness 1, up to this share of wheel travel is lost
  double odom_trans_noise_fraction = 0.02;  ///< std of the relative error of each step's distance
  double odom_rot_noise_fraction = 0.02;    ///< std of the relative error of each step's turn
  double odom_rot_noise_rad_per_sqrt_m = 0.01;  ///< heading random walk: std after 1 m driven
  double odom_yaw_bias_rad_per_m = 0.001;  ///< systematic heading drift (wheel radius mismatch)
  // Horizontal laser.
  int laser_beams = 271;
  double laser_fov_rad = 270.0 * M_PI / 180.0;
  double laser_range_m = 20.0;
  double laser_min_range_m = 0.05;
  double laser_height_m = 0.3;            ///< above the ground under the robot
  double laser_noise_std_m = 0.01;        ///< range noise on smooth ground
  double laser_rough_noise_std_m = 0.05;  ///< extra range noise at roughness 1, full speed
  /// Std of the robot's random pitch and roll at roughness 1 and full speed (rubble rocks it).
  double tilt_rough_std_rad = 0.1;
  double tilt_speed_floor = 0.3;  ///< share of the rocking that remains at zero speed
  // Tilted laser.
  int tilted_beams = 91;
  double tilted_fov_rad = 90.0 * M_PI / 180.0;
  double tilted_range_m = 8.0;
  double tilted_height_m = 0.5;
  double tilted_pitch_rad = 0.165;   ///< pitched down so it hits flat ground ~3 m ahead
  double tilted_noise_std_m = 0.01;  ///< range noise along the beam
  double rubble_height_std_m =
      0.05;                   ///< bumps of the rubble seen by the tilted laser at roughness 1
  double hole_depth_m = 3.0;  ///< a hole's floor below the ground
  // Victim sensor.
  double victim_period_s = 0.5;
  double victim_range_m = 6.0;
  double victim_fov_rad = 90.0 * M_PI / 180.0;
  double victim_detect_max_prob = 0.9;   ///< per run, a visible victim at the sensor
  double victim_pos_noise_std_m = 0.15;  ///< at the sensor; grows to 2x at range
  double victim_z_noise_std_m = 0.1;
  double false_positive_base_per_run = 0.002;    ///< expected false positives per run, clean scene
  double false_positive_clutter_per_run = 0.15;  ///< extra at clutter 1 (rubble in view)
  int clutter_samples = 16;  ///< points sampled in the field of view to measure clutter
  double false_positive_max_z_m = 1.5;
  // Photos.
  PhotoModelOptions photo;
  double photo_max_range_m = 12.0;
  double viewpoint_separation_rad = 30.0 * M_PI / 180.0;  ///< bearings this far apart are distinct
  // Battery.
  double battery_idle_per_s = 1.0 / 3600.0;  ///< electronics: 1 h on a full charge
  double battery_per_m = 4.0e-4;             ///< driving: 2.5 km on a full charge
  double battery_rough_factor = 1.0;         ///< driving costs (1 + this * roughness)
  // Communication.
  bool comm_requires_line_of_sight = false;
  // Hazards.
  double stall_rate_per_s = 0.2;  ///< stall rate at roughness 1 and stall_ref_speed_mps
  double stall_ref_speed_mps = 1.0;
  double stall_speed_exponent = 2.0;
  double stall_slope_weight = 0.5;  ///< a slope of big_ramp_slope_rad counts as this much roughness
  double big_ramp_slope_rad = 15.0 * M_PI / 180.0;  ///< the slope that counts fully in hardness
  double escape_rate_per_s = 0.5;                   ///< escape rate of ideal manoeuvring
  double escape_speed_scale_mps = 0.25;             ///< escape falls as exp(-|v| / this)
  double escape_variety_floor = 0.05;               ///< share of escape left to monotonous commands
  double escape_variety_tau_s = 2.0;                ///< memory of command changes
  double escape_dv_ref_mps = 0.1;                   ///< a change of v this large is full variety
  double escape_domega_ref_radps = 0.5;             ///< a change of ω this large is full variety
  double escape_min_v_mps = 0.02;  ///< below this and escape_min_omega_radps: no attempt
  double escape_min_omega_radps = 0.05;
  double stall_unsolvable_after_s = 60.0;
  /// The sensitivity study's one knob (docs/simulation.md, "The hazard scale"): stall onsets are
  /// this many times as likely (multiplies stall_rate_per_s) and escapes this many times as slow
  /// (divides escape_rate_per_s). 1 is the simulator as documented; > 0. The same for every rule
  /// set: it never depends on what drives the robot.
  double hazard_scale = 1.0;
  // Computation only (no physical effect).
  /// Ray casts skip runs of cells known to be free and below the beam (a distance to the nearest
  /// wall or outside cell and the highest ground around each cell, both within this many cells;
  /// docs/simulation.md, "Ray casting"). The skipped cells are stepped through with the same
  /// arithmetic, so every range is bit-identical to the plain cell-by-cell cast (0), only
  /// cheaper. In [0, 64].
  int ray_skip_max_cells = 16;

  /// Throws ctxsar::LogicError naming the first field out of range.
  void validate() const;
};

/// The simulated robot and its world. Owned and stepped by one thread (the S loop); const
/// member functions may be called from other threads only while no step runs. Deterministic:
/// the same World, options, seed and commands give identical outputs (no wall clock anywhere).
class Simulator {
 public:
  /// Copies the world's walls (events add walls to the copy). Validates the options and the
  /// events (throws ctxsar::LogicError). The robot starts at world.start(), odometry equal to
  /// it. `events` are injected on top of the world's own (obstacle_falls) events; all fire in
  /// time order (stable) at the first step starting at or after their at_s.
  Simulator(const World& world, SimOptions options, std::uint64_t seed,
            std::vector<SimEvent> events = {});
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Advances dt_s with `command` in force: events, motion, hazards, battery, sensors. Returns
  /// this step's output (valid until the next step). After the mission has ended, time still
  /// advances but nothing moves and no sensor reports. Throws ctxsar::LogicError on a
  /// non-finite command.
  const StepOutput& step(const SimCommand& command);

  /// Photographs target `id` (a detection id) from the current true pose. Throws
  /// ctxsar::LogicError for an id never reported by the victim sensor. After the mission ended,
  /// returns a failed photo.
  PhotoResult takePhoto(int id);

  double time() const;
  const robot::Pose2D& truePose() const;
  /// The robot's dead reckoning, starting at world.start(): drifts with slip and noise.
  const robot::Pose2D& odometryPose() const;
  /// Ground height under the robot's centre, metres.
  double groundZ() const;
  bool stalled() const;
  const std::vector<StallInterval>& stalls() const;
  bool alive() const;
  Fate fate() const;
  /// The time the robot's life ended (onset of the unsolvable hazard), or empty while alive.
  std::optional<double> timeToLive() const;
  double battery() const;  ///< in [0, 1]
  bool inComm() const;
  /// Distance driven by the true robot, metres.
  double distanceTravelled() const;
  /// Ground truth: is this detection id a true victim.
  bool isTrueVictim(int id) const;
  /// The walls as they are now (the world's plus fallen obstacles).
  bool isWallAt(double x_m, double y_m) const;
  const StepOutput& lastOutput() const;
  /// A fault with a duration (stall, sensor_dropout, planner_failure, comm_blackout) of this
  /// type covers the current time. The mission asks it for kPlannerFailure (FailingPlanner).
  bool faultActive(SimEventType type) const;
  /// Events fired so far (world events included), in firing order.
  const std::vector<SimEvent>& firedEvents() const;
  const SimOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxsar::sim
