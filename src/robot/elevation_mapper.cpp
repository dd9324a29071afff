#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/elevation_mapper.hpp>
#include <octomap/OcTree.h>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace ctxsar::robot {
namespace {

void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw LogicError("ElevationMapperOptions." + std::string(field) + " = " +
                     std::to_string(value) + ": expected " + expected);
  }
}

bool finite(const Point3& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m);
}

// Running mean of the z of the returns that fell in one voxel: it gives the ground height to a
// few millimetres where the voxel alone gives it to resolution_m. The count is capped (both
// halved) so that the mean follows a changing surface.
struct ZStat {
  double sum_m = 0.0;
  std::uint32_t count = 0;
};
constexpr std::uint32_t kZStatCap = 64;

enum class ColumnState : std::uint8_t { kUnknown, kGround, kMissing };

struct Sample {
  ColumnState state = ColumnState::kUnknown;
  double height_m = 0.0;  // relative to the floor, when kGround
  double x_m = 0.0, y_m = 0.0;
  bool hole = false;
};

struct StepRun {
  int first = 0;  // first Δ position (bins first .. last + span)
  int last = 0;
  double height_m = 0.0;
  bool accepted = false;
};

constexpr int kStepSpanBins = 2;  // a step is looked for as the height change over two bins

}  // namespace

struct ElevationMapper::Impl {
  explicit Impl(const ElevationMapperOptions& o) : tree(o.resolution_m) {
    tree.setProbHit(o.prob_hit);
    tree.setProbMiss(o.prob_miss);
  }
  octomap::OcTree tree;
  std::unordered_map<octomap::OcTreeKey, ZStat, octomap::OcTreeKey::KeyHash> z_stats;
  std::unordered_set<std::uint64_t> critical;
  // Scratch sets reused by every integrate() (cleared, not freed).
  octomap::KeySet free_keys, occupied_keys;
  octomap::KeyRay ray;
};

namespace {

bool cellKey(double x_m, double y_m, double res, std::uint64_t& key) {
  const double fx = std::floor(x_m / res), fy = std::floor(y_m / res);
  if (!(std::fabs(fx) < 2.0e9 && std::fabs(fy) < 2.0e9)) return false;
  const auto ix = static_cast<std::uint32_t>(static_cast<std::int64_t>(fx) + (1LL << 31));
  const auto iy = static_cast<std::uint32_t>(static_cast<std::int64_t>(fy) + (1LL << 31));
  key = (static_cast<std::uint64_t>(ix) << 32) | iy;
  return true;
}

}  // namespace

ElevationMapper::ElevationMapper(ElevationMapperOptions options) : options_(options) {
  const auto& o = options_;
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(pos(o.resolution_m) && o.resolution_m >= 0.01 && o.resolution_m <= 1.0, "resolution_m",
          o.resolution_m, "in [0.01, 1]");
  require(o.ray_mode == ElevationRayMode::kEndpointsOnly ||
              o.ray_mode == ElevationRayMode::kShortRays,
          "ray_mode", static_cast<double>(o.ray_mode), "kEndpointsOnly or kShortRays");
  require(pos(o.short_ray_m) && o.short_ray_m <= 100.0, "short_ray_m", o.short_ray_m,
          "in (0, 100]");
  require(std::isfinite(o.prob_hit) && o.prob_hit > 0.5 && o.prob_hit < 1.0, "prob_hit",
          o.prob_hit, "in (0.5, 1)");
  require(std::isfinite(o.prob_miss) && o.prob_miss > 0.0 && o.prob_miss < 0.5, "prob_miss",
          o.prob_miss, "in (0, 0.5)");
  require(pos(o.sensor_height_m), "sensor_height_m", o.sensor_height_m, "a finite value > 0");
  require(nonneg(o.corridor_start_m), "corridor_start_m", o.corridor_start_m,
          "a finite value >= 0");
  require(std::isfinite(o.lookahead_m) && o.lookahead_m >= o.corridor_start_m + o.resolution_m &&
              o.lookahead_m <= 50.0,
          "lookahead_m", o.lookahead_m, "in [corridor_start_m + resolution_m, 50]");
  require(std::isfinite(o.corridor_half_width_m) &&
              2.0 * o.corridor_half_width_m >= o.resolution_m && o.corridor_half_width_m <= 10.0,
          "corridor_half_width_m", o.corridor_half_width_m, "in [resolution_m / 2, 10]");
  require(std::isfinite(o.slope_window_m) && o.slope_window_m >= 2.0 * o.resolution_m &&
              o.slope_window_m <= o.lookahead_m - o.corridor_start_m,
          "slope_window_m", o.slope_window_m,
          "in [2 * resolution_m, lookahead_m - corridor_start_m]");
  require(std::isfinite(o.small_ramp_slope_deg) && o.small_ramp_slope_deg > 0.0 &&
              o.small_ramp_slope_deg < 90.0,
          "small_ramp_slope_deg", o.small_ramp_slope_deg, "in (0, 90)");
  require(std::isfinite(o.big_ramp_slope_deg) && o.big_ramp_slope_deg > o.small_ramp_slope_deg &&
              o.big_ramp_slope_deg < 90.0,
          "big_ramp_slope_deg", o.big_ramp_slope_deg, "in (small_ramp_slope_deg, 90)");
  require(pos(o.step_small_m), "step_small_m", o.step_small_m, "a finite value > 0");
  require(std::isfinite(o.step_big_m) && o.step_big_m > o.step_small_m, "step_big_m",
          o.step_big_m, "a finite value > step_small_m");
  require(std::isfinite(o.step_max_width_m) && o.step_max_width_m >= o.resolution_m,
          "step_max_width_m", o.step_max_width_m, "a finite value >= resolution_m");
  require(pos(o.hole_depth_m), "hole_depth_m", o.hole_depth_m, "a finite value > 0");
  require(std::isfinite(o.hole_min_size_m) && o.hole_min_size_m >= o.resolution_m,
          "hole_min_size_m", o.hole_min_size_m, "a finite value >= resolution_m");
  require(nonneg(o.hole_free_margin_m), "hole_free_margin_m", o.hole_free_margin_m,
          "a finite value >= 0");
  require(std::isfinite(o.max_ground_rise_m) && o.max_ground_rise_m > o.step_big_m,
          "max_ground_rise_m", o.max_ground_rise_m, "a finite value > step_big_m");
  require(std::isfinite(o.ground_search_depth_m) && o.ground_search_depth_m > o.hole_depth_m,
          "ground_search_depth_m", o.ground_search_depth_m, "a finite value > hole_depth_m");
  require(std::isfinite(o.min_known_lane_fraction) && o.min_known_lane_fraction > 0.0 &&
              o.min_known_lane_fraction <= 1.0,
          "min_known_lane_fraction", o.min_known_lane_fraction, "in (0, 1]");
  require(o.stairs_min_steps >= 2, "stairs_min_steps", o.stairs_min_steps, ">= 2");
  impl_ = std::make_unique<Impl>(options_);
}

ElevationMapper::~ElevationMapper() = default;
ElevationMapper::ElevationMapper(ElevationMapper&&) noexcept = default;
ElevationMapper& ElevationMapper::operator=(ElevationMapper&&) noexcept = default;

bool ElevationMapper::integrate(const TiltedScanCloud& cloud) {
  if (!params_.enabled) return false;
  auto& t = impl_->tree;
  const auto bad = [](const char* what, std::size_t i, const Point3& p, const char* why) {
    return InputError("", 0,
                      std::string("TiltedScanCloud.") + what + "[" + std::to_string(i) +
                          "] = (" + std::to_string(p.x_m) + ", " + std::to_string(p.y_m) + ", " +
                          std::to_string(p.z_m) + "): " + why);
  };
  octomap::OcTreeKey key;
  const Point3& o = cloud.sensor_origin;
  if (!finite(o) || !t.coordToKeyChecked(o.x_m, o.y_m, o.z_m, key)) {
    throw bad("sensor_origin", 0, o, "expected finite coordinates within the OcTree's range");
  }
  // Validate everything first: a bad point changes nothing.
  for (std::size_t i = 0; i < cloud.hits.size(); ++i) {
    const Point3& p = cloud.hits[i];
    if (!finite(p) || !t.coordToKeyChecked(p.x_m, p.y_m, p.z_m, key)) {
      throw bad("hits", i, p, "expected finite coordinates within the OcTree's range");
    }
  }
  for (std::size_t i = 0; i < cloud.no_returns.size(); ++i) {
    const Point3& p = cloud.no_returns[i];
    if (!finite(p) || !t.coordToKeyChecked(p.x_m, p.y_m, p.z_m, key)) {
      throw bad("no_returns", i, p, "expected finite coordinates within the OcTree's range");
    }
  }

  auto& free_keys = impl_->free_keys;
  auto& occupied_keys = impl_->occupied_keys;
  free_keys.clear();
  occupied_keys.clear();
  const octomap::point3d origin(static_cast<float>(o.x_m), static_cast<float>(o.y_m),
                                static_cast<float>(o.z_m));
  const bool rays = options_.ray_mode == ElevationRayMode::kShortRays;
  auto clearTail = [&](const Point3& p) {
    const octomap::point3d end(static_cast<float>(p.x_m), static_cast<float>(p.y_m),
                               static_cast<float>(p.z_m));
    octomap::point3d start = origin;
    const octomap::point3d d = end - origin;
    const double len = d.norm();
    if (len > options_.short_ray_m) {
      start = end - d * static_cast<float>(options_.short_ray_m / len);
    }
    if (t.computeRayKeys(start, end, impl_->ray)) {
      free_keys.insert(impl_->ray.begin(), impl_->ray.end());
    }
  };
  for (const Point3& p : cloud.hits) {
    t.coordToKeyChecked(p.x_m, p.y_m, p.z_m, key);
    if (rays) clearTail(p);
    occupied_keys.insert(key);
    ZStat& s = impl_->z_stats[key];
    if (s.count >= kZStatCap) {
      s.sum_m *= 0.5;
      s.count /= 2;
    }
    s.sum_m += p.z_m;
    ++s.count;
  }
  if (rays) {
    for (const Point3& p : cloud.no_returns) clearTail(p);
  }
  // As insertPointCloud: each voxel is updated once per sweep, a hit winning over a miss.
  for (const auto& k : free_keys) {
    if (occupied_keys.find(k) == occupied_keys.end()) t.updateNode(k, false);
  }
  for (const auto& k : occupied_keys) t.updateNode(k, true);
  return true;
}

namespace {

// One column of the OcTree read as ground: the top occupied voxel in the band, or missing
// ground (no occupied voxel, but free space seen well below the floor), or unknown.
ColumnState readColumn(const octomap::OcTree& t,
                       const std::unordered_map<octomap::OcTreeKey, ZStat,
                                                octomap::OcTreeKey::KeyHash>& z_stats,
                       const ElevationMapperOptions& o, double x_m, double y_m, double floor_z_m,
                       double& z_m) {
  octomap::OcTreeKey top, bottom;
  if (!t.coordToKeyChecked(x_m, y_m, floor_z_m + o.max_ground_rise_m, top) ||
      !t.coordToKeyChecked(x_m, y_m, floor_z_m - o.ground_search_depth_m, bottom)) {
    return ColumnState::kUnknown;
  }
  const double free_limit = floor_z_m - o.hole_free_margin_m + 1e-9;
  const double half = 0.5 * t.getResolution();
  bool free_below = false;
  for (unsigned kz = top[2];; --kz) {
    const octomap::OcTreeKey k(top[0], top[1], static_cast<octomap::key_type>(kz));
    const octomap::OcTreeNode* n = t.search(k);
    if (n != nullptr) {
      if (t.isNodeOccupied(n)) {
        const auto it = z_stats.find(k);
        z_m = (it != z_stats.end() && it->second.count > 0) ? it->second.sum_m / it->second.count
                                                            : t.keyToCoord(k.k[2]);
        return ColumnState::kGround;
      }
      if (t.keyToCoord(k.k[2]) + half <= free_limit) free_below = true;
    }
    if (kz == bottom[2]) break;
  }
  return free_below ? ColumnState::kMissing : ColumnState::kUnknown;
}

double median(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

}  // namespace

bool ElevationMapper::groundHeight(double x_m, double y_m, double floor_z_m, double& z_m) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(floor_z_m)) return false;
  return readColumn(impl_->tree, impl_->z_stats, options_, x_m, y_m, floor_z_m, z_m) ==
         ColumnState::kGround;
}

const ElevationDetections& ElevationMapper::detectAhead(const Pose2D& robot_pose,
                                                        double sensor_z_m) {
  detections_ = {};
  if (!params_.enabled) return detections_;
  if (!std::isfinite(robot_pose.x_m) || !std::isfinite(robot_pose.y_m) ||
      !std::isfinite(robot_pose.yaw_rad) || !std::isfinite(sensor_z_m)) {
    throw InputError("", 0,
                     "ElevationMapper::detectAhead: robot pose (" + std::to_string(robot_pose.x_m) +
                         ", " + std::to_string(robot_pose.y_m) + ", " +
                         std::to_string(robot_pose.yaw_rad) + ") and sensor z " +
                         std::to_string(sensor_z_m) + ": expected finite values");
  }
  const auto& o = options_;
  const double floor_z = sensor_z_m - o.sensor_height_m;
  const double length = o.lookahead_m - o.corridor_start_m;
  const int bins = std::max(1, static_cast<int>(std::lround(length / o.resolution_m)));
  const int lanes =
      std::max(1, static_cast<int>(std::lround(2.0 * o.corridor_half_width_m / o.resolution_m)));
  const double bin_m = length / bins;
  const double lane_m = 2.0 * o.corridor_half_width_m / lanes;
  const double c = std::cos(robot_pose.yaw_rad), s = std::sin(robot_pose.yaw_rad);

  // 1. Sample the corridor: bins along the heading, lanes across it.
  std::vector<Sample> samples(static_cast<std::size_t>(bins) * lanes);
  auto at = [&](int b, int l) -> Sample& {
    return samples[static_cast<std::size_t>(b) * lanes + l];
  };
  for (int b = 0; b < bins; ++b) {
    const double along = o.corridor_start_m + (b + 0.5) * bin_m;
    for (int l = 0; l < lanes; ++l) {
      const double across = -o.corridor_half_width_m + (l + 0.5) * lane_m;
      Sample& smp = at(b, l);
      smp.x_m = robot_pose.x_m + c * along - s * across;
      smp.y_m = robot_pose.y_m + s * along + c * across;
      double z = 0.0;
      smp.state = readColumn(impl_->tree, impl_->z_stats, o, smp.x_m, smp.y_m, floor_z, z);
      smp.height_m = z - floor_z;
      smp.hole = smp.state == ColumnState::kMissing ||
                 (smp.state == ColumnState::kGround && smp.height_m < -o.hole_depth_m);
    }
  }

  // 2. Holes: 4-connected patches of hole samples spanning hole_min_size_m along and across.
  const double eps = 1e-9;
  std::vector<int> label(samples.size(), -1);
  std::vector<std::size_t> stack, patch;
  for (std::size_t start = 0; start < samples.size(); ++start) {
    if (!samples[start].hole || label[start] >= 0) continue;
    patch.clear();
    stack.assign(1, start);
    label[start] = static_cast<int>(start);
    int min_b = bins, max_b = -1, min_l = lanes, max_l = -1;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      patch.push_back(i);
      const int b = static_cast<int>(i) / lanes, l = static_cast<int>(i) % lanes;
      min_b = std::min(min_b, b), max_b = std::max(max_b, b);
      min_l = std::min(min_l, l), max_l = std::max(max_l, l);
      const int nb[4][2] = {{b - 1, l}, {b + 1, l}, {b, l - 1}, {b, l + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[0] >= bins || n[1] < 0 || n[1] >= lanes) continue;
        const std::size_t j = static_cast<std::size_t>(n[0]) * lanes + n[1];
        if (samples[j].hole && label[j] < 0) {
          label[j] = static_cast<int>(start);
          stack.push_back(j);
        }
      }
    }
    const double along = (max_b - min_b + 1) * bin_m, across = (max_l - min_l + 1) * lane_m;
    const double need_across = std::min(o.hole_min_size_m, 2.0 * o.corridor_half_width_m);
    if (along + eps >= o.hole_min_size_m && across + eps >= need_across) {
      detections_.hole_ahead = true;
      for (const std::size_t i : patch) markCritical(samples[i].x_m, samples[i].y_m);
    }
  }

  // 3. The ground profile: per bin, the median height of its non-hole ground samples.
  const double nan = std::nan("");
  std::vector<double> profile(bins, nan);
  std::vector<double> heights;
  const auto need = static_cast<std::size_t>(std::ceil(o.min_known_lane_fraction * lanes - eps));
  for (int b = 0; b < bins; ++b) {
    heights.clear();
    for (int l = 0; l < lanes; ++l) {
      const Sample& smp = at(b, l);
      if (smp.state == ColumnState::kGround && !smp.hole) heights.push_back(smp.height_m);
    }
    if (!heights.empty() && heights.size() >= need) {
      profile[b] = median(heights);
      ++detections_.known_bins;
    }
  }
  auto known = [&](int b) { return b >= 0 && b < bins && !std::isnan(profile[b]); };

  // 4. Steps: maximal runs of positions whose two-bin height change exceeds step_small_m in
  // one direction. A short run is a step (if flat on both sides); a long one is a slope.
  std::vector<StepRun> runs;
  const int max_run = std::max(1, static_cast<int>(std::lround(o.step_max_width_m / bin_m)));
  for (int i = 0; i + kStepSpanBins < bins;) {
    const double d = known(i) && known(i + kStepSpanBins)
                         ? profile[i + kStepSpanBins] - profile[i]
                         : 0.0;
    if (std::fabs(d) < o.step_small_m) {
      ++i;
      continue;
    }
    StepRun run{i, i, 0.0, false};
    int j = i + 1;
    for (; j + kStepSpanBins < bins && known(j) && known(j + kStepSpanBins); ++j) {
      const double dj = profile[j + kStepSpanBins] - profile[j];
      if (std::fabs(dj) < o.step_small_m || (dj > 0) != (d > 0)) break;
      run.last = j;
    }
    run.height_m = profile[run.last + kStepSpanBins] - profile[run.first];
    const bool flat_before =
        known(run.first + 1) &&
        std::fabs(profile[run.first + 1] - profile[run.first]) < o.step_small_m;
    const bool flat_after =
        known(run.last + kStepSpanBins - 1) &&
        std::fabs(profile[run.last + kStepSpanBins] - profile[run.last + kStepSpanBins - 1]) <
            o.step_small_m;
    run.accepted = run.last - run.first + 1 <= max_run && flat_before && flat_after;
    runs.push_back(run);
    i = j;
  }
  std::vector<bool> near_step(bins, false);
  int ups = 0, downs = 0;
  for (const StepRun& r : runs) {
    if (r.last - r.first + 1 > max_run) continue;  // a slope: left to the slope fit
    for (int b = r.first; b <= r.last + kStepSpanBins; ++b) near_step[b] = true;
    if (!r.accepted) continue;
    detections_.max_step_m = std::max(detections_.max_step_m, std::fabs(r.height_m));
    (r.height_m > 0 ? ups : downs) += 1;
  }

  // 5. Slopes: least-squares fits over windows of known bins that hold no step.
  const int window = std::max(2, static_cast<int>(std::lround(o.slope_window_m / bin_m)));
  for (int b0 = 0; b0 + window <= bins; ++b0) {
    bool usable = true;
    for (int b = b0; b < b0 + window && usable; ++b) usable = known(b) && !near_step[b];
    if (!usable) continue;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int b = b0; b < b0 + window; ++b) {
      const double x = b * bin_m, y = profile[b];
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double n = window;
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    detections_.max_slope_deg =
        std::max(detections_.max_slope_deg, std::atan(std::fabs(slope)) * 180.0 / M_PI);
  }

  // 6. Stairs: repeated accepted steps in one direction; their stretch of corridor is critical.
  if (ups >= o.stairs_min_steps || downs >= o.stairs_min_steps) {
    detections_.stairs = true;
    const bool up = ups >= o.stairs_min_steps;
    int first = bins, last = -1;
    for (const StepRun& r : runs) {
      if (!r.accepted || (r.height_m > 0) != up) continue;
      first = std::min(first, r.first);
      last = std::max(last, r.last + kStepSpanBins);
    }
    for (int b = first; b <= last; ++b) {
      for (int l = 0; l < lanes; ++l) {
        const Sample& smp = at(b, l);
        if (smp.state == ColumnState::kGround) markCritical(smp.x_m, smp.y_m);
      }
    }
  }

  // 7. Classify: small_ramp only when nothing big is ahead.
  const double slope = detections_.max_slope_deg, step = detections_.max_step_m;
  detections_.big_ramp = slope >= o.big_ramp_slope_deg || step >= o.step_big_m - eps;
  detections_.small_ramp = !detections_.big_ramp && (slope >= o.small_ramp_slope_deg ||
                                                     step >= o.step_small_m - eps);
  return detections_;
}

void ElevationMapper::markCritical(double x_m, double y_m) {
  std::uint64_t key = 0;
  if (cellKey(x_m, y_m, options_.resolution_m, key)) impl_->critical.insert(key);
}

bool ElevationMapper::isCritical(double x_m, double y_m) const {
  std::uint64_t key = 0;
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return false;
  return cellKey(x_m, y_m, options_.resolution_m, key) && impl_->critical.count(key) > 0;
}

std::vector<std::pair<double, double>> ElevationMapper::criticalNear(double x_m, double y_m,
                                                                     double radius_m) const {
  std::vector<std::pair<double, double>> out;
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !(radius_m >= 0.0) || impl_->critical.empty()) {
    return out;
  }
  const double res = options_.resolution_m;
  const double r2 = radius_m * radius_m;
  auto centre = [res](std::uint64_t key) {
    const auto ix = static_cast<std::int64_t>(key >> 32) - (1LL << 31);
    const auto iy = static_cast<std::int64_t>(key & 0xffffffffULL) - (1LL << 31);
    return std::pair<double, double>{(static_cast<double>(ix) + 0.5) * res,
                                     (static_cast<double>(iy) + 0.5) * res};
  };
  auto consider = [&](std::uint64_t key) {
    const auto p = centre(key);
    const double dx = p.first - x_m, dy = p.second - y_m;
    if (dx * dx + dy * dy <= r2) out.push_back(p);
  };
  const double side = 2.0 * radius_m / res + 2.0;
  if (std::isfinite(radius_m) && side * side < static_cast<double>(impl_->critical.size())) {
    const auto x0 = static_cast<std::int64_t>(std::floor((x_m - radius_m) / res));
    const auto x1 = static_cast<std::int64_t>(std::floor((x_m + radius_m) / res));
    const auto y0 = static_cast<std::int64_t>(std::floor((y_m - radius_m) / res));
    const auto y1 = static_cast<std::int64_t>(std::floor((y_m + radius_m) / res));
    for (std::int64_t ix = x0; ix <= x1; ++ix) {
      for (std::int64_t iy = y0; iy <= y1; ++iy) {
        std::uint64_t key = 0;
        if (cellKey((static_cast<double>(ix) + 0.5) * res, (static_cast<double>(iy) + 0.5) * res,
                    res, key) &&
            impl_->critical.count(key) > 0) {
          consider(key);
        }
      }
    }
  } else {
    for (const std::uint64_t key : impl_->critical) consider(key);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t ElevationMapper::criticalCount() const { return impl_->critical.size(); }

std::size_t ElevationMapper::octreeLeafCount() const { return impl_->tree.getNumLeafNodes(); }

void ElevationMapper::clear() {
  impl_ = std::make_unique<Impl>(options_);
  detections_ = {};
}

}  // namespace ctxsar::robot
