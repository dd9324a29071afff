#pragma once
/// @file
/// The victim manager S module: keeps the victim sensor's detections, picks the victim to handle
/// (the nearest confirmed one not handled yet), drives the robot to a photo standpoint and takes
/// the photos Table 2's switches ask for (docs/mission.md).

#include <ctxsar/context/snapshot.hpp>
#include <ctxsar/mission/module_params.hpp>
#include <ctxsar/robot/laser_scan.hpp>
#include <ctxsar/robot/path_planner.hpp>
#include <ctxsar/sim/simulator.hpp>

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <vector>

namespace ctxsar::mission {

struct VictimManagerOptions {
  double snap_distance_m = 2.0;            ///< photo standpoint's distance from the victim
  double increased_snap_distance_m = 4.0;  ///< with increase_snap_distance
  int multi_photo_count = 3;               ///< photos with multi_photo on
  /// Bearing step between the viewpoints of multi_photo (0.7 rad = 40°, more than the
  /// simulator's 30° viewpoint separation).
  double multi_photo_step_rad = 0.7;
  double reach_tolerance_m = 0.6;     ///< a standpoint this close counts as reached
  int min_sightings = 2;              ///< a detection id seen this often is a confirmed victim
  double max_pick_distance_m = 10.0;  ///< farther confirmed detections wait
  double give_up_s = 40.0;  ///< per victim: then the photos are taken from where the robot is
  /// No photo of a newly picked victim before this (s): the next context cycle first decides
  /// multi_photo / take_snapshot / increase_snap_distance for it (the rules read currentVictim).
  double decide_delay_s = 1.0;
  /// Throws ctxsar::LogicError naming the first field out of range.
  void validate() const;
};

/// Takes one photo of detection `id` from the robot's true pose (the simulator's photo model).
using Photographer = std::function<sim::PhotoResult(int id)>;

/// Owned and called by the S loop's thread; not thread-safe.
class VictimManager {
 public:
  explicit VictimManager(VictimManagerOptions options = {});
  void setParams(const VictimManagerParams& params) { params_ = params; }
  const VictimManagerParams& params() const { return params_; }

  /// Adds one run of the victim sensor (map frame). The position of an id is the mean of its
  /// sightings.
  void addDetections(const std::vector<sim::VictimDetection>& detections);

  /// One S step at t_s with the robot at `pose` (its estimate). Picks a victim when none is
  /// handled, takes the photos that are due through `photo`, and returns the standpoint the
  /// navigator should drive to (empty: the victim manager does not need the robot).
  /// `goal_failed` says the navigator could not reach the last standpoint.
  std::optional<robot::Waypoint> update(double t_s, const robot::Pose2D& pose, bool goal_failed,
                                        const Photographer& photo);

  /// The confirmed detections not handled yet plus the current one (for the snapshot).
  std::vector<context::Detection> detections() const;
  std::optional<int> currentVictim() const { return current_; }
  /// Detection ids of which at least one photo showed a victim.
  std::size_t victimsPhotographed() const { return photographed_.size(); }
  const std::set<int>& photographedIds() const { return photographed_; }
  std::size_t photosTaken() const { return photos_taken_; }
  std::size_t confirmedCount() const;

 private:
  struct Track {
    int id = 0;
    double sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
    int sightings = 0;
    double x() const { return sum_x / sightings; }
    double y() const { return sum_y / sightings; }
    double z() const { return sum_z / sightings; }
  };
  void shoot(const Photographer& photo);
  void finish();
  robot::Waypoint standpoint(int k) const;

  VictimManagerOptions options_;
  VictimManagerParams params_;
  std::map<int, Track> tracks_;
  std::set<int> handled_;
  std::set<int> photographed_;
  std::optional<int> current_;
  double base_bearing_rad_ = 0.0;  ///< victim → robot when the victim was picked
  int photos_of_current_ = 0;
  double started_s_ = 0.0;
  std::size_t photos_taken_ = 0;
};

}  // namespace ctxsar::mission
