#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/victim_manager.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace ctxsar::mission {

void VictimManagerOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw LogicError(std::string("VictimManagerOptions::") + name +
                       " must be positive and finite");
  };
  positive(snap_distance_m, "snap_distance_m");
  positive(increased_snap_distance_m, "increased_snap_distance_m");
  positive(multi_photo_step_rad, "multi_photo_step_rad");
  positive(reach_tolerance_m, "reach_tolerance_m");
  positive(max_pick_distance_m, "max_pick_distance_m");
  positive(give_up_s, "give_up_s");
  if (!(decide_delay_s >= 0.0) || !std::isfinite(decide_delay_s))
    throw LogicError("VictimManagerOptions::decide_delay_s must be >= 0");
  if (multi_photo_count < 1)
    throw LogicError("VictimManagerOptions::multi_photo_count must be >= 1");
  if (min_sightings < 1) throw LogicError("VictimManagerOptions::min_sightings must be >= 1");
}

VictimManager::VictimManager(VictimManagerOptions options) : options_(options) {
  options_.validate();
}

void VictimManager::addDetections(const std::vector<sim::VictimDetection>& detections) {
  for (const auto& d : detections) {
    auto& t = tracks_[d.id];
    t.id = d.id;
    t.sum_x += d.x_m;
    t.sum_y += d.y_m;
    t.sum_z += d.z_m;
    ++t.sightings;
  }
}

std::size_t VictimManager::confirmedCount() const {
  std::size_t n = 0;
  for (const auto& [id, t] : tracks_) n += t.sightings >= options_.min_sightings ? 1 : 0;
  return n;
}

std::vector<context::Detection> VictimManager::detections() const {
  std::vector<context::Detection> out;
  for (const auto& [id, t] : tracks_)
    if (t.sightings >= options_.min_sightings && (!handled_.contains(id) || current_ == id))
      out.push_back({id, {t.x(), t.y()}, t.z()});
  return out;
}

robot::Waypoint VictimManager::standpoint(int k) const {
  const Track& t = tracks_.at(*current_);
  const double d = params_.increase_snap_distance ? options_.increased_snap_distance_m
                                                  : options_.snap_distance_m;
  // Viewpoints 0, +step, -step, +2 step, ... around the bearing the robot came from.
  const int ring = (k + 1) / 2;
  const double offset = (k % 2 == 1 ? 1.0 : -1.0) * ring * options_.multi_photo_step_rad;
  const double b = base_bearing_rad_ + (k == 0 ? 0.0 : offset);
  return {t.x() + d * std::cos(b), t.y() + d * std::sin(b)};
}

void VictimManager::shoot(const Photographer& photo) {
  const sim::PhotoResult r = photo(*current_);
  ++photos_taken_;
  ++photos_of_current_;
  if (r.shows_victim) photographed_.insert(*current_);
}

void VictimManager::finish() {
  handled_.insert(*current_);
  current_.reset();
}

std::optional<robot::Waypoint> VictimManager::update(double t_s, const robot::Pose2D& pose,
                                                     bool goal_failed, const Photographer& photo) {
  if (!current_) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [id, t] : tracks_) {
      if (t.sightings < options_.min_sightings || handled_.contains(id)) continue;
      const double dist = std::hypot(t.x() - pose.x_m, t.y() - pose.y_m);
      if (dist <= options_.max_pick_distance_m && dist < best) {
        best = dist;
        current_ = id;
      }
    }
    if (!current_) return std::nullopt;
    const Track& t = tracks_.at(*current_);
    base_bearing_rad_ = std::atan2(pose.y_m - t.y(), pose.x_m - t.x());
    photos_of_current_ = 0;
    started_s_ = t_s;
    goal_failed = false;
  }
  const bool deciding = t_s - started_s_ < options_.decide_delay_s;
  if (!deciding) {
    if (params_.take_snapshot) {  // from where the robot is, one photo
      shoot(photo);
      finish();
      return std::nullopt;
    }
    const int wanted = params_.multi_photo ? options_.multi_photo_count : 1;
    if (t_s - started_s_ > options_.give_up_s) {
      shoot(photo);
      finish();
      return std::nullopt;
    }
    const robot::Waypoint sp = standpoint(photos_of_current_);
    const bool reached =
        std::hypot(sp.x_m - pose.x_m, sp.y_m - pose.y_m) <= options_.reach_tolerance_m;
    if (reached || goal_failed) shoot(photo);  // unreachable standpoint: the best shot from here
    if (photos_of_current_ >= wanted) {
      finish();
      return std::nullopt;
    }
  }
  return standpoint(photos_of_current_);
}

}  // namespace ctxsar::mission
