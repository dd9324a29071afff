#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/photo_model.hpp>
#include <string>

namespace ctxsar::sim {

namespace {
void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok)
    throw LogicError(std::string("PhotoModelOptions.") + field + " = " + std::to_string(value) +
                     ": expected " + expected);
}
}  // namespace

PhotoModel::PhotoModel(PhotoModelOptions o) : options_(o) {
  require(std::isfinite(o.max_success) && o.max_success > 0.0 && o.max_success <= 1.0,
          "max_success", o.max_success, "in (0, 1]");
  require(std::isfinite(o.camera_height_m) && o.camera_height_m >= 0.0, "camera_height_m",
          o.camera_height_m, "finite and >= 0");
  require(std::isfinite(o.vertical_half_fov_rad) && o.vertical_half_fov_rad > 0.0 &&
              o.vertical_half_fov_rad < M_PI / 2,
          "vertical_half_fov_rad", o.vertical_half_fov_rad, "in (0, pi/2)");
  require(std::isfinite(o.elevation_falloff_rad) && o.elevation_falloff_rad > 0.0,
          "elevation_falloff_rad", o.elevation_falloff_rad, "finite and > 0");
  require(std::isfinite(o.half_resolution_range_m) && o.half_resolution_range_m > 0.0,
          "half_resolution_range_m", o.half_resolution_range_m, "finite and > 0");
  require(std::isfinite(o.resolution_exponent) && o.resolution_exponent > 0.0,
          "resolution_exponent", o.resolution_exponent, "finite and > 0");
}

double PhotoModel::shotProbability(double victim_z_m, double distance_m) const {
  const auto& o = options_;
  if (!std::isfinite(victim_z_m) || !std::isfinite(distance_m)) return 0.0;
  distance_m = std::max(0.0, distance_m);
  const double p_res =
      1.0 / (1.0 + std::pow(distance_m / o.half_resolution_range_m, o.resolution_exponent));
  const double angle = std::fabs(std::atan2(victim_z_m - o.camera_height_m, distance_m));
  const double p_elev =
      angle <= o.vertical_half_fov_rad
          ? 1.0
          : std::exp(-(angle - o.vertical_half_fov_rad) / o.elevation_falloff_rad);
  return std::clamp(o.max_success * p_res * p_elev, 0.0, 1.0);
}

double PhotoModel::expectedSuccess(double q, double occlusion, int distinct_viewpoints) {
  if (!std::isfinite(q) || !std::isfinite(occlusion)) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  occlusion = std::clamp(occlusion, 0.0, 1.0);
  return 1.0 - std::pow(1.0 - q * (1.0 - occlusion), std::max(0, distinct_viewpoints));
}

double VictimPhotos::angleBetween(double a, double b) {
  return std::fabs(std::remainder(a - b, 2.0 * M_PI));
}

}  // namespace ctxsar::sim
