#pragma once
/// @file
/// A planar laser scan (the robot's horizontal laser) and the 2-D pose type the mapping modules
/// use. Frames: `world` is the map frame (metres, radians, x right, y up, as the grids);
/// `robot` is the robot's base frame; the scan's own frame is the sensor's.

#include <cmath>
#include <cstddef>
#include <vector>

namespace ctxsar::robot {

/// A planar pose: position in metres, heading in radians (counter-clockwise from +x).
/// Used both for the robot in the world frame and for the sensor in the robot frame.
struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  friend bool operator==(const Pose2D&, const Pose2D&) = default;
};

/// `a ⊕ b`: pose b (expressed in a's frame) composed onto a.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
          std::remainder(a.yaw_rad + b.yaw_rad, 2.0 * M_PI)};
}

/// `a⁻¹`: the inverse transform, so that compose(a, inverse(a)) is the identity.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {-c * a.x_m - s * a.y_m, s * a.x_m - c * a.y_m, std::remainder(-a.yaw_rad, 2.0 * M_PI)};
}

/// One sweep of a planar laser, as sensor_msgs/LaserScan: beam i points at
/// `angle_min_rad + i * angle_increment_rad` in the sensor frame.
///
/// A range that is NaN, ±inf, or >= `range_max_m` means "no return within range" (free space
/// up to range_max along the beam); a range below `range_min_m` is ignored. Value type, no
/// invariants beyond what `valid()` checks.
struct LaserScan {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 30.0;
  std::vector<float> ranges_m;
  /// Where the sensor is mounted, in the robot frame.
  Pose2D sensor_in_robot;

  /// Bearing of beam i in the sensor frame (radians).
  double angleOf(std::size_t i) const {
    return angle_min_rad + static_cast<double>(i) * angle_increment_rad;
  }
  /// True when beam i has a usable return: finite, >= range_min_m and < range_max_m.
  bool isHit(std::size_t i) const {
    const float r = ranges_m[i];
    return std::isfinite(r) && r >= range_min_m && r < range_max_m;
  }
  /// Finite, positive range_max_m, 0 <= range_min_m < range_max_m, finite angles.
  bool valid() const {
    return std::isfinite(range_max_m) && range_max_m > 0.0 && std::isfinite(range_min_m) &&
           range_min_m >= 0.0 && range_min_m < range_max_m && std::isfinite(angle_min_rad) &&
           std::isfinite(angle_increment_rad);
  }
};

}  // namespace ctxsar::robot
