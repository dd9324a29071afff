#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/simulator.hpp>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>

namespace ctxsar::sim {

namespace {

constexpr std::uint8_t kFree = 0, kWall = 1, kOutside = 2;
// Skips shorter than this many cells cost more to set up than they save (callgrind).
constexpr std::uint8_t kMinSkip = 3;

void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok)
    throw LogicError(std::string("SimOptions.") + field + " = " + std::to_string(value) +
                     ": expected " + expected);
}
void positive(double v, const char* field) {
  require(std::isfinite(v) && v > 0.0, field, v, "finite and > 0");
}
void nonNegative(double v, const char* field) {
  require(std::isfinite(v) && v >= 0.0, field, v, "finite and >= 0");
}
void fraction(double v, const char* field) {
  require(std::isfinite(v) && v >= 0.0 && v <= 1.0, field, v, "in [0, 1]");
}

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

constexpr double kGravity_mps2 = 9.81;
/// The length of path over which the rate of change of the body's tilt is measured (roll-over's
/// dynamic term): a wheel's radius (the P3-AT's 21.5 cm wheels), the scale at which a wheel feels
/// a change of slope; fixed, so that the rate does not depend on the grid's resolution.
constexpr double kTiltRateBaseline_m = 0.1;

/// The sources of randomness (docs/simulation.md, "Random numbers"). Each draws from an engine
/// of its own, seeded from (mission seed, source), so that how often one source draws (a laser
/// with more beams, a robot that drives elsewhere) never moves another source's numbers.
enum class Source : std::uint64_t {
  kLaser = 1,
  kTiltedLaser,  // the tilted laser's range noise and the rubble's bumps
  kOdometry,
  kSlip,
  kRocking,  // the body's random pitch and roll on rubble
  kEscape,
  kVictimSensor,
  kPhantoms,  // false positives: the clutter samples and the phantoms themselves
  kPhotos,
  kStallOnset,  // drawn by place, not from an engine (Impl::stallExposure)
};

/// SplitMix64's finaliser: a bijection of 64-bit words whose outputs pass as independent.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
std::uint64_t sourceKey(std::uint64_t seed, Source s) {
  return mix(mix(seed) ^ static_cast<std::uint64_t>(s));
}
/// A uniform number in [0, 1) from a 64-bit word (its top 53 bits).
double unitOf(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

/// One source's engine with its own distributions (a normal distribution caches a value, so it
/// cannot be shared between engines).
struct Stream {
  std::mt19937_64 engine;
  std::normal_distribution<double> normal_dist{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_dist{0.0, 1.0};
  Stream(std::uint64_t seed, Source s) : engine(sourceKey(seed, s)) {}
  double uniform() { return uniform_dist(engine); }
  double normal() { return normal_dist(engine); }
};

enum class RayKind { kMiss, kWallHit, kGroundHit };
struct RayHit {
  RayKind kind = RayKind::kMiss;
  double t_m = 0.0;  ///< horizontal distance
  long cell = -1;    ///< the cell hit
};

}  // namespace

void SimOptions::validate() const {
  require(std::isfinite(dt_s) && dt_s >= 0.01 && dt_s <= 0.2, "dt_s", dt_s, "in [0.01, 0.2] s");
  positive(robot_radius_m, "robot_radius_m");
  positive(max_speed_mps, "max_speed_mps");
  positive(max_omega_radps, "max_omega_radps");
  positive(track_width_m, "track_width_m");
  positive(wheelbase_m, "wheelbase_m");
  positive(com_height_m, "com_height_m");
  nonNegative(body_gyration_m, "body_gyration_m");
  fraction(slip_max_fraction, "slip_max_fraction");
  nonNegative(odom_trans_noise_fraction, "odom_trans_noise_fraction");
  nonNegative(odom_rot_noise_fraction, "odom_rot_noise_fraction");
  nonNegative(odom_rot_noise_rad_per_sqrt_m, "odom_rot_noise_rad_per_sqrt_m");
  require(std::isfinite(odom_yaw_bias_rad_per_m), "odom_yaw_bias_rad_per_m",
          odom_yaw_bias_rad_per_m, "finite");
  require(laser_beams >= 2 && laser_beams <= 4096, "laser_beams", laser_beams, "in [2, 4096]");
  require(std::isfinite(laser_fov_rad) && laser_fov_rad > 0.0 && laser_fov_rad <= 2.0 * M_PI,
          "laser_fov_rad", laser_fov_rad, "in (0, 2 pi]");
  positive(laser_range_m, "laser_range_m");
  require(std::isfinite(laser_min_range_m) && laser_min_range_m >= 0.0 &&
              laser_min_range_m < laser_range_m,
          "laser_min_range_m", laser_min_range_m, ">= 0 and < laser_range_m");
  positive(laser_height_m, "laser_height_m");
  nonNegative(laser_noise_std_m, "laser_noise_std_m");
  nonNegative(laser_rough_noise_std_m, "laser_rough_noise_std_m");
  nonNegative(tilt_rough_std_rad, "tilt_rough_std_rad");
  fraction(tilt_speed_floor, "tilt_speed_floor");
  require(tilted_beams >= 1 && tilted_beams <= 4096, "tilted_beams", tilted_beams, "in [1, 4096]");
  require(std::isfinite(tilted_fov_rad) && tilted_fov_rad >= 0.0 && tilted_fov_rad < M_PI,
          "tilted_fov_rad", tilted_fov_rad, "in [0, pi)");
  positive(tilted_range_m, "tilted_range_m");
  positive(tilted_height_m, "tilted_height_m");
  require(std::isfinite(tilted_pitch_rad) && tilted_pitch_rad > 0.0 && tilted_pitch_rad < M_PI / 2,
          "tilted_pitch_rad", tilted_pitch_rad, "in (0, pi/2)");
  nonNegative(tilted_noise_std_m, "tilted_noise_std_m");
  nonNegative(rubble_height_std_m, "rubble_height_std_m");
  positive(hole_depth_m, "hole_depth_m");
  positive(victim_period_s, "victim_period_s");
  positive(victim_range_m, "victim_range_m");
  require(std::isfinite(victim_fov_rad) && victim_fov_rad > 0.0 && victim_fov_rad <= 2.0 * M_PI,
          "victim_fov_rad", victim_fov_rad, "in (0, 2 pi]");
  fraction(victim_detect_max_prob, "victim_detect_max_prob");
  nonNegative(victim_pos_noise_std_m, "victim_pos_noise_std_m");
  nonNegative(victim_z_noise_std_m, "victim_z_noise_std_m");
  nonNegative(false_positive_base_per_run, "false_positive_base_per_run");
  nonNegative(false_positive_clutter_per_run, "false_positive_clutter_per_run");
  require(clutter_samples >= 1 && clutter_samples <= 1024, "clutter_samples", clutter_samples,
          "in [1, 1024]");
  nonNegative(false_positive_max_z_m, "false_positive_max_z_m");
  positive(photo_max_range_m, "photo_max_range_m");
  require(std::isfinite(viewpoint_separation_rad) && viewpoint_separation_rad > 0.0 &&
              viewpoint_separation_rad <= M_PI,
          "viewpoint_separation_rad", viewpoint_separation_rad, "in (0, pi]");
  nonNegative(battery_idle_per_s, "battery_idle_per_s");
  nonNegative(battery_per_m, "battery_per_m");
  nonNegative(battery_rough_factor, "battery_rough_factor");
  nonNegative(stall_rate_per_s, "stall_rate_per_s");
  positive(stall_ref_speed_mps, "stall_ref_speed_mps");
  positive(stall_speed_exponent, "stall_speed_exponent");
  nonNegative(stall_slope_weight, "stall_slope_weight");
  require(std::isfinite(big_ramp_slope_rad) && big_ramp_slope_rad > 0.0 &&
              big_ramp_slope_rad < M_PI / 2,
          "big_ramp_slope_rad", big_ramp_slope_rad, "in (0, pi/2)");
  nonNegative(escape_rate_per_s, "escape_rate_per_s");
  positive(escape_speed_scale_mps, "escape_speed_scale_mps");
  fraction(escape_variety_floor, "escape_variety_floor");
  positive(escape_variety_tau_s, "escape_variety_tau_s");
  positive(escape_dv_ref_mps, "escape_dv_ref_mps");
  positive(escape_domega_ref_radps, "escape_domega_ref_radps");
  nonNegative(escape_min_v_mps, "escape_min_v_mps");
  nonNegative(escape_min_omega_radps, "escape_min_omega_radps");
  positive(hazard_scale, "hazard_scale");
  positive(stall_unsolvable_after_s, "stall_unsolvable_after_s");
  require(ray_skip_max_cells >= 0 && ray_skip_max_cells <= 64, "ray_skip_max_cells",
          ray_skip_max_cells, "in [0, 64]");
}

struct Simulator::Impl {
  SimOptions o;
  PhotoModel photo;
  world::GridGeometry g;
  std::vector<std::uint8_t> block;  // kFree / kWall / kOutside
  std::vector<float> ground_m;      // hole cells lowered by hole_depth_m
  std::vector<float> surface_m;     // where the wheels roll: ground_m, hole cells at their rim
  std::vector<float> rough;         // [0, 1]
  std::vector<std::uint8_t> hole;
  // Ray-cast acceleration (cast()): skip[i] = R - 3 where R = min(Chebyshev distance in cells
  // from cell i to the nearest non-free cell or the grid's border, ray_skip_max_cells), 0 when
  // that is <= 0; ground_max_m[i] = the highest ground_m within ray_skip_max_cells of cell i.
  std::vector<std::uint8_t> skip;
  std::vector<float> ground_max_m;
  // Per-beam constants of the two lasers, computed once with the expressions the scans used to
  // evaluate every step (the same values, bit for bit).
  std::vector<double> h_cos_phi, h_sin_phi;  // horizontal beam i: cos and sin of its bearing
  struct TiltedBeam {
    double psi_r = 0.0;      ///< bearing in the robot frame
    double e0 = 0.0;         ///< elevation without the base's pitch and roll
    double cos_psi_r = 0.0;  ///< cos(psi_r), sin(psi_r)
    double sin_psi_r = 0.0;
  };
  std::vector<TiltedBeam> tilted_beams;
  std::vector<Victim> victims;
  std::vector<CommStation> stations;
  std::vector<SimEvent> events;  // the world's and the injected ones, by time (stable)
  std::size_t next_event = 0;
  std::vector<SimEvent> fired;
  std::optional<double> jam_until_s;  // a stall event holds the wheels until then

  Stream laser_rng, tilted_rng, odom_rng, slip_rng, rocking_rng, escape_rng, victim_rng,
      phantom_rng, photo_rng;
  std::uint64_t stall_key;             // sourceKey(seed, kStallOnset): stall onsets by place
  std::vector<std::uint32_t> entries;  // per cell: how often the robot's centre has entered it
  long visit_cell = -1;                // the cell of the present visit (-1: a new one begins)
  double visit_threshold = 0.0;        // -ln(1 - u) of the visit's uniform number
  double visit_hazard = 0.0;           // the visit's hazard so far

  double t_s = 0.0;
  robot::Pose2D pose, odom;
  double distance_m = 0.0;
  double battery = 1.0;
  bool stalled = false;
  std::vector<StallInterval> stalls;
  double variety = 0.0;
  SimCommand prev{};
  Fate fate = Fate::kAlive;
  std::optional<double> ttl;
  double pitch_rad = 0.0, roll_rad = 0.0;
  double next_victim_s = 0.0;
  int next_fp_id = 0;
  std::map<int, Point3d> false_positives;  // id -> where the phantom is
  std::set<int> reported_victims;
  std::map<int, VictimPhotos> photos;  // target id -> its viewpoints so far
  StepOutput out;

  Impl(const World& w, SimOptions opt, std::uint64_t seed, std::vector<SimEvent> injected)
      : o((opt.validate(), opt)),
        photo(opt.photo),
        g(w.geometry()),
        laser_rng(seed, Source::kLaser),
        tilted_rng(seed, Source::kTiltedLaser),
        odom_rng(seed, Source::kOdometry),
        slip_rng(seed, Source::kSlip),
        rocking_rng(seed, Source::kRocking),
        escape_rng(seed, Source::kEscape),
        victim_rng(seed, Source::kVictimSensor),
        phantom_rng(seed, Source::kPhantoms),
        photo_rng(seed, Source::kPhotos),
        stall_key(sourceKey(seed, Source::kStallOnset)) {
    const std::size_t n = static_cast<std::size_t>(g.width) * g.height;
    block.assign(n, kFree);
    ground_m.assign(n, 0.0f);
    rough.assign(n, 0.0f);
    hole.assign(n, 0);
    entries.assign(n, 0);
    const auto& terr = w.terrain();
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = w.walls().data[i];
      block[i] = v == 100 ? kWall : (v < 0 ? kOutside : kFree);
      if (terr.height) ground_m[i] = static_cast<float>(terr.height->data[i] * terr.height_scale_m);
      if (terr.roughness) rough[i] = static_cast<float>(terr.roughness->data[i] / 255.0);
      surface_m.push_back(ground_m[i]);
      if (terr.holes && terr.holes->data[i] < Terrain::kHoleBelow) {
        hole[i] = 1;
        ground_m[i] -= static_cast<float>(o.hole_depth_m);
      }
    }
    victims = w.victims();
    stations = w.commStations();
    for (const auto& b : w.events()) events.push_back(fromBlockEvent(b));
    for (auto& e : injected) {
      e.validate();
      events.push_back(std::move(e));
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const SimEvent& a, const SimEvent& b) { return a.at_s < b.at_s; });
    pose = {w.start().x_m, w.start().y_m, wrap(w.start().yaw_rad)};
    odom = pose;
    next_fp_id = static_cast<int>(victims.size());
    buildSkip();
    const double angle_min = -o.laser_fov_rad / 2.0;
    const double increment = o.laser_fov_rad / (o.laser_beams - 1);
    for (int i = 0; i < o.laser_beams; ++i) {
      const double phi = angle_min + static_cast<double>(i) * increment;
      h_cos_phi.push_back(std::cos(phi));
      h_sin_phi.push_back(std::sin(phi));
    }
    const double ca = std::cos(o.tilted_pitch_rad), sa = std::sin(o.tilted_pitch_rad);
    for (int i = 0; i < o.tilted_beams; ++i) {
      const double phi = o.tilted_beams == 1 ? 0.0
                                             : -o.tilted_fov_rad / 2.0 +
                                                   i * o.tilted_fov_rad / (o.tilted_beams - 1);
      const double dx = ca * std::cos(phi), dy = std::sin(phi), dz = -sa * std::cos(phi);
      TiltedBeam b;
      b.psi_r = std::atan2(dy, dx);
      b.e0 = std::atan2(dz, std::hypot(dx, dy));
      b.cos_psi_r = std::cos(b.psi_r);
      b.sin_psi_r = std::sin(b.psi_r);
      tilted_beams.push_back(b);
    }
  }

  /// Fills skip and ground_max_m (see their comment). The Chebyshev distance transform is
  /// exact: two raster passes over the 8-neighbourhood, distances capped at ray_skip_max_cells.
  void buildSkip() {
    const int cap = o.ray_skip_max_cells;
    const int w = g.width, h = g.height;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    skip.assign(n, 0);
    if (cap == 0) return;
    std::vector<std::uint8_t> d(n);
    // Distance to the nearest non-free cell, the cells beyond the border counting as non-free.
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (block[i] != kFree) {
          d[i] = 0;
          continue;
        }
        int v = std::min({cap, x + 1, y + 1, w - x, h - y});
        if (x > 0) v = std::min(v, d[i - 1] + 1);
        if (y > 0) {
          v = std::min(v, d[i - w] + 1);
          if (x > 0) v = std::min(v, d[i - w - 1] + 1);
          if (x + 1 < w) v = std::min(v, d[i - w + 1] + 1);
        }
        d[i] = static_cast<std::uint8_t>(v);
      }
    }
    for (int y = h - 1; y >= 0; --y) {
      for (int x = w - 1; x >= 0; --x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        int v = d[i];
        if (v == 0) continue;
        if (x + 1 < w) v = std::min(v, d[i + 1] + 1);
        if (y + 1 < h) {
          v = std::min(v, d[i + w] + 1);
          if (x + 1 < w) v = std::min(v, d[i + w + 1] + 1);
          if (x > 0) v = std::min(v, d[i + w - 1] + 1);
        }
        d[i] = static_cast<std::uint8_t>(v);
      }
    }
    for (std::size_t i = 0; i < n; ++i) skip[i] = static_cast<std::uint8_t>(std::max(0, d[i] - 3));
    // Highest ground within the (2 cap + 1)^2 window: a separable running maximum.
    std::vector<float> rows(n);
    ground_max_m.resize(n);
    for (int y = 0; y < h; ++y) {
      const float* src = ground_m.data() + static_cast<std::size_t>(y) * w;
      float* dst = rows.data() + static_cast<std::size_t>(y) * w;
      windowMax(src, 1, dst, 1, w, cap);
    }
    for (int x = 0; x < w; ++x) windowMax(rows.data() + x, w, ground_max_m.data() + x, w, h, cap);
  }

  /// dst[k] = max of src[j] for |j - k| <= r, 0 <= j < n (strides in elements): van Herk's
  /// running maximum, blocks of 2r + 1 with a prefix and a suffix maximum each (O(n)).
  static void windowMax(const float* src, std::size_t ss, float* dst, std::size_t ds, int n,
                        int r) {
    const int k = 2 * r + 1;
    std::vector<float> pre(n), suf(n);
    for (int b = 0; b < n; b += k) {
      const int e = std::min(n, b + k);
      pre[b] = src[static_cast<std::size_t>(b) * ss];
      for (int i = b + 1; i < e; ++i)
        pre[i] = std::max(pre[i - 1], src[static_cast<std::size_t>(i) * ss]);
      suf[e - 1] = src[static_cast<std::size_t>(e - 1) * ss];
      for (int i = e - 2; i >= b; --i)
        suf[i] = std::max(suf[i + 1], src[static_cast<std::size_t>(i) * ss]);
    }
    // [i - r, i + r] clipped spans at most two blocks: the suffix maximum of its part in the
    // first and the prefix maximum of its part in the second (or the one block's part).
    for (int i = 0; i < n; ++i) {
      const int lo = std::max(0, i - r), hi = std::min(n - 1, i + r);
      const float m = lo / k == hi / k ? windowSlow(src, ss, lo, hi) : std::max(suf[lo], pre[hi]);
      dst[static_cast<std::size_t>(i) * ds] = m;
    }
  }
  static float windowSlow(const float* src, std::size_t ss, int lo, int hi) {
    float m = src[static_cast<std::size_t>(lo) * ss];
    for (int j = lo + 1; j <= hi; ++j) m = std::max(m, src[static_cast<std::size_t>(j) * ss]);
    return m;
  }

  /// A free cell became a wall (an obstacle fell): lowers skip around it. ground_max_m is
  /// unchanged (walls do not change the ground).
  void markWall(int ix, int iy) {
    if (o.ray_skip_max_cells == 0) return;
    const int cap = o.ray_skip_max_cells;
    for (int y = std::max(0, iy - cap); y <= std::min(g.height - 1, iy + cap); ++y) {
      for (int x = std::max(0, ix - cap); x <= std::min(g.width - 1, ix + cap); ++x) {
        const int dist = std::max(std::abs(x - ix), std::abs(y - iy));
        auto& s = skip[static_cast<std::size_t>(y) * g.width + x];
        s = static_cast<std::uint8_t>(std::min<int>(s, std::max(0, dist - 3)));
      }
    }
  }

  long cellIndex(double x, double y) const {
    const double fx = std::floor((x - g.origin_x_m) / g.resolution_m);
    const double fy = std::floor((y - g.origin_y_m) / g.resolution_m);
    if (!(fx >= 0 && fy >= 0 && fx < g.width && fy < g.height)) return -1;
    return static_cast<long>(fy) * g.width + static_cast<long>(fx);
  }
  double groundAt(double x, double y) const {
    const long i = cellIndex(x, y);
    return i < 0 ? 0.0 : (hole[i] ? ground_m[i] + o.hole_depth_m : ground_m[i]);
  }
  double roughAt(double x, double y) const {
    const long i = cellIndex(x, y);
    return i < 0 ? 0.0 : rough[i];
  }
  bool floorAt(double x, double y) const {
    const long i = cellIndex(x, y);
    return i >= 0 && block[i] == kFree;
  }
  bool holeAt(double x, double y) const {
    const long i = cellIndex(x, y);
    return i >= 0 && hole[i];
  }
  /// The ground a wheel rolls on at (x, y): bilinear between the centres of the floor cells
  /// around it, so that a ramp is a plane and a step a ramp one cell long; a hole is bridged at
  /// its rim's height (a robot whose centre enters it falls). Wall and outside cells take no
  /// part (their height is not ground a wheel can touch): the weights of the floor cells among
  /// the four are renormalised, and with none of them the point's own cell gives the height.
  double surfaceAt(double x, double y) const {
    const double fx = (x - g.origin_x_m) / g.resolution_m - 0.5;
    const double fy = (y - g.origin_y_m) / g.resolution_m - 0.5;
    const double x0 = std::floor(fx), y0 = std::floor(fy);
    const double tx = fx - x0, ty = fy - y0;
    double sum = 0.0, weight = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double cx = x0 + (k & 1), cy = y0 + (k >> 1);
      if (cx < 0.0 || cy < 0.0 || cx >= g.width || cy >= g.height) continue;
      const std::size_t i = static_cast<std::size_t>(cy) * g.width + static_cast<std::size_t>(cx);
      if (block[i] != kFree) continue;
      const double w = ((k & 1) ? tx : 1.0 - tx) * ((k >> 1) ? ty : 1.0 - ty);
      sum += w * surface_m[i];
      weight += w;
    }
    if (weight > 1e-12) return sum / weight;
    return groundAt(x, y);
  }

  /// Number of wall or outside cells the footprint at (x, y) overlaps.
  int overlap(double x, double y) const {
    const double r = o.robot_radius_m, res = g.resolution_m;
    const int ix0 = static_cast<int>(std::floor((x - r - g.origin_x_m) / res));
    const int ix1 = static_cast<int>(std::floor((x + r - g.origin_x_m) / res));
    const int iy0 = static_cast<int>(std::floor((y - r - g.origin_y_m) / res));
    const int iy1 = static_cast<int>(std::floor((y + r - g.origin_y_m) / res));
    int n = 0;
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const bool inside = ix >= 0 && iy >= 0 && ix < g.width && iy < g.height;
        if (inside && block[static_cast<std::size_t>(iy) * g.width + ix] == kFree) continue;
        const double cx0 = g.origin_x_m + ix * res, cy0 = g.origin_y_m + iy * res;
        const double dx = std::max({cx0 - x, 0.0, x - (cx0 + res)});
        const double dy = std::max({cy0 - y, 0.0, y - (cy0 + res)});
        if (dx * dx + dy * dy < r * r) ++n;
      }
    }
    return n;
  }

  /// Casts a ray from (x0, y0, z0) at heading psi with elevation slope tan_e (dz per horizontal
  /// metre) through the cells (Amanatides-Woo DDA) up to horizontal distance max_m. A wall cell
  /// stops it; an outside cell ends it without a return; the ground stops it where the beam
  /// goes below the cell's height (a step face at the cell's entry, or inside the cell).
  ///
  /// Skipping (skip, ground_max_m): from a cell c with skip s > 0, every cell the ray enters
  /// before t_in + s * res lies within s + 2 cells of c (the entry point is on c's boundary),
  /// hence is free, and its ground is at most ground_max_m[c]. If the beam is above that at
  /// both ends of [t_in, t_in + (s + 2) res] (z = z0 + t tan_e rounds monotonically in t, so
  /// then also in between) and max_m is beyond, none of those cells can stop the ray: they are
  /// stepped through without being tested, with the very additions of the plain loop, so the
  /// cast returns bit-identically what the plain loop returns.
  RayHit cast(double x0, double y0, double z0, double psi, double tan_e, double max_m,
              bool use_ground) const {
    const double res = g.resolution_m;
    const double dx = std::cos(psi), dy = std::sin(psi);
    const double gx = (x0 - g.origin_x_m) / res, gy = (y0 - g.origin_y_m) / res;
    int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double tdx = std::fabs(dx) < 1e-12 ? kInf : res / std::fabs(dx);
    const double tdy = std::fabs(dy) < 1e-12 ? kInf : res / std::fabs(dy);
    double tmx = std::fabs(dx) < 1e-12 ? kInf : (dx > 0 ? (ix + 1 - gx) : (gx - ix)) * tdx;
    double tmy = std::fabs(dy) < 1e-12 ? kInf : (dy > 0 ? (iy + 1 - gy) : (gy - iy)) * tdy;
    double t_in = 0.0;
    // One DDA step into the next cell the ray enters (forced inline: called on every cell).
    const auto step = [&]() __attribute__((always_inline)) {
      if (tmx < tmy) {
        tmx += tdx;
        ix += sx;
      } else {
        tmy += tdy;
        iy += sy;
      }
    };
    while (true) {
      if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) return {};
      const long idx = static_cast<long>(iy) * g.width + ix;
      if (block[idx] == kOutside) return {};
      if (block[idx] == kWall) return {RayKind::kWallHit, t_in, idx};
      const double t_out = std::min({tmx, tmy, max_m});
      if (use_ground) {
        const double h = ground_m[idx];
        const double z_in = z0 + t_in * tan_e;
        if (z_in <= h) return {RayKind::kGroundHit, t_in, idx};
        const double z_out = z0 + t_out * tan_e;
        if (z_out <= h) return {RayKind::kGroundHit, t_in + (z_in - h) / (-tan_e), idx};
      }
      if (t_out >= max_m) return {};
      if (skip[idx] >= kMinSkip) {
        const double t_lim = t_in + skip[idx] * res;
        const double t_end = t_lim + 2.0 * res;
        const double hm = ground_max_m[idx];
        if (t_end < max_m && (!use_ground || (z0 + t_in * tan_e > hm && z0 + t_end * tan_e > hm))) {
          // The plain loop steps, in increasing t, every x-crossing and every y-crossing below
          // t_lim, and leaves t_in at the last of them. The two sequences of additions do not
          // depend on each other, so they are run one after the other: the same values, without
          // the plain loop's hard-to-predict choice between them at every cell.
          double last_x = -kInf, last_y = -kInf;
          int nx = 0, ny = 0;
          while (tmx < t_lim) {
            last_x = tmx;
            tmx += tdx;
            ++nx;
          }
          while (tmy < t_lim) {
            last_y = tmy;
            tmy += tdy;
            ++ny;
          }
          if (nx + ny > 0) {
            ix += sx * nx;
            iy += sy * ny;
            t_in = std::max(last_x, last_y);
            continue;  // test the cell the skip ended in
          }
        }
      }
      t_in = t_out;
      step();
    }
  }

  bool lineOfSight(double x0, double y0, double x1, double y1) const {
    const double d = std::hypot(x1 - x0, y1 - y0);
    if (d < 1e-9) return true;
    return cast(x0, y0, 0.0, std::atan2(y1 - y0, x1 - x0), 0.0, d, false).kind == RayKind::kMiss;
  }

  const Victim* victimById(int id) const {
    for (const auto& v : victims)
      if (v.id == id) return &v;
    return nullptr;
  }

  /// A fault of this type whose window covers time t (see SimEvent::activeAt).
  bool faultAt(SimEventType type, double t, unsigned sensors = kSensorAll) const {
    for (const auto& e : events) {
      if (e.at_s > t + 1e-9) break;
      if (e.type == type && e.activeAt(t) &&
          (type != SimEventType::kSensorDropout || (e.sensors & sensors) != 0))
        return true;
    }
    return false;
  }

  /// Fires the events due at the start of this step (docs/simulation.md, "Events and faults").
  void applyEvents() {
    while (next_event < events.size() && events[next_event].at_s <= t_s + 1e-9) {
      const SimEvent& e = events[next_event++];
      fired.push_back(e);
      switch (e.type) {
        case SimEventType::kObstacleFalls:
          fallObstacle(e.block);
          break;
        case SimEventType::kStall:
          jam_until_s = std::max(jam_until_s.value_or(0.0), e.at_s + e.duration_s);
          if (!stalled) {
            stalled = true;
            stalls.push_back({t_s, std::nullopt});
          }
          break;
        case SimEventType::kBatteryDrop:
          battery =
              e.to_level ? std::min(battery, *e.to_level) : std::max(0.0, battery - e.by_amount);
          break;
        case SimEventType::kVictimAppears: {
          Victim v = e.victim;
          v.id = next_fp_id++;
          victims.push_back(v);
          break;
        }
        case SimEventType::kLocalizationJump:
          odom.x_m += e.dx_m;
          odom.y_m += e.dy_m;
          odom.yaw_rad = wrap(odom.yaw_rad + e.dyaw_rad);
          break;
        case SimEventType::kSensorDropout:
        case SimEventType::kPlannerFailure:
        case SimEventType::kCommBlackout:
          break;  // windows, asked through faultAt
      }
    }
    // The jam is over: the wheels turn again, and the stall ends now.
    if (jam_until_s && t_s + 1e-9 >= *jam_until_s) {
      jam_until_s.reset();
      if (stalled) {
        stalled = false;
        stalls.back().end_s = t_s;
      }
    }
  }

  /// Walls fall along the block's segment (free cells within width_m / 2 of it).
  void fallObstacle(const BlockEvent& e) {
    {
      const double half = std::max(e.width_m / 2.0, 0.71 * g.resolution_m);
      const double minx = std::min(e.x0_m, e.x1_m) - half, maxx = std::max(e.x0_m, e.x1_m) + half;
      const double miny = std::min(e.y0_m, e.y1_m) - half, maxy = std::max(e.y0_m, e.y1_m) + half;
      const double res = g.resolution_m;
      const double sx = e.x1_m - e.x0_m, sy = e.y1_m - e.y0_m, len2 = sx * sx + sy * sy;
      const int ix0 = std::max(0, static_cast<int>(std::floor((minx - g.origin_x_m) / res)));
      const int ix1 =
          std::min(g.width - 1, static_cast<int>(std::floor((maxx - g.origin_x_m) / res)));
      const int iy0 = std::max(0, static_cast<int>(std::floor((miny - g.origin_y_m) / res)));
      const int iy1 =
          std::min(g.height - 1, static_cast<int>(std::floor((maxy - g.origin_y_m) / res)));
      for (int iy = iy0; iy <= iy1; ++iy) {
        for (int ix = ix0; ix <= ix1; ++ix) {
          const double cx = g.origin_x_m + (ix + 0.5) * res, cy = g.origin_y_m + (iy + 0.5) * res;
          double u = len2 > 0 ? ((cx - e.x0_m) * sx + (cy - e.y0_m) * sy) / len2 : 0.0;
          u = std::clamp(u, 0.0, 1.0);
          const double d = std::hypot(cx - (e.x0_m + u * sx), cy - (e.y0_m + u * sy));
          auto& b = block[static_cast<std::size_t>(iy) * g.width + ix];
          if (d <= half && b == kFree) {
            b = kWall;
            markWall(ix, iy);
          }
        }
      }
    }
  }

  /// The body's tilt on the terrain with its centre at (x, y), heading yaw: the slope of the
  /// ground surface between the footprint's front and back edge (pitch, nose up positive) and
  /// between its left and right edge (roll, left side up positive); 0 where a sample is not
  /// floor. The footprint's edge stands for where the wheels touch (docs/simulation.md).
  void terrainTilt(double x, double y, double yaw, double& pitch, double& roll) const {
    const double r = o.robot_radius_m, c = std::cos(yaw), s = std::sin(yaw);
    auto slope = [&](double ux, double uy) {
      const double fx = x + r * ux, fy = y + r * uy;
      const double bx = x - r * ux, by = y - r * uy;
      if (!floorAt(fx, fy) || !floorAt(bx, by)) return 0.0;
      return std::atan2(surfaceAt(fx, fy) - surfaceAt(bx, by), 2.0 * r);
    };
    pitch = slope(c, s);
    roll = slope(-s, c);
  }
  void terrainTilt(double& pitch, double& roll) const {
    terrainTilt(pose.x_m, pose.y_m, pose.yaw_rad, pitch, roll);
  }

  /// Does the body tip over about one axis (docs/simulation.md, "Roll-over")? `tilt` is the
  /// body's angle about it, `rate` how fast the terrain turns it (rad/s, same sign convention),
  /// `half_base` the distance from the centre to the wheels' contact line it would tip over.
  /// Statically when the centre of mass is past that line; dynamically when the rotational
  /// energy of the rate, about the contact line, lifts the centre of mass past it.
  bool tipsAbout(double tilt, double rate, double half_base) const {
    const double tip = std::atan2(half_base, o.com_height_m);
    if (std::fabs(tilt) >= tip) return true;
    if (rate == 0.0) return false;
    // The edge the rotation turns the body toward: the near one when it leans further, the far
    // one when it swings back (over a crest).
    const double margin = tip - (rate > 0.0 ? tilt : -tilt);
    const double arm = std::hypot(half_base, o.com_height_m);
    const double inertia = arm * arm + o.body_gyration_m * o.body_gyration_m;  // per unit mass
    return 0.5 * inertia * rate * rate >= kGravity_mps2 * arm * (1.0 - std::cos(margin));
  }

  /// The body's pitch and roll this step as the sensors feel them (pitch_rad, roll_rad): the
  /// terrain's, and rubble rocking it at random, more at speed.
  void rock(double speed_frac) {
    double tp = 0.0, tr = 0.0;
    terrainTilt(tp, tr);
    const double sigma = o.tilt_rough_std_rad * roughAt(pose.x_m, pose.y_m) *
                         (o.tilt_speed_floor + (1.0 - o.tilt_speed_floor) * speed_frac);
    pitch_rad = tp + sigma * rocking_rng.normal();
    roll_rad = tr + sigma * rocking_rng.normal();
  }

  /// Roll-over during a step that moved the robot from (x0, y0) to its pose at `v` (signed, m/s,
  /// along the heading). Checked every 1/8 cell along the way, so that no speed steps over a
  /// narrow place where it would tip: the body's tilt on the terrain and the rate at which the
  /// terrain turns it, v times the change of that tilt per metre along the path (over
  /// kTiltRateBaseline_m, centred). The rubble's random rocking is left out: it is drawn anew
  /// every step, so its part would depend on the step's length.
  bool rollsOver(double x0, double y0, double v) const {
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const double h = 0.5 * kTiltRateBaseline_m;
    const double dx = pose.x_m - x0, dy = pose.y_m - y0;
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / (g.resolution_m / 8.0))));
    for (int k = 1; k <= n; ++k) {
      const double x = x0 + dx * k / n, y = y0 + dy * k / n;
      double tp = 0.0, tr = 0.0, fp = 0.0, fr = 0.0, bp = 0.0, br = 0.0;
      terrainTilt(x, y, pose.yaw_rad, tp, tr);
      terrainTilt(x + h * c, y + h * s, pose.yaw_rad, fp, fr);
      terrainTilt(x - h * c, y - h * s, pose.yaw_rad, bp, br);
      const double pitch_rate = v * (fp - bp) / (2.0 * h), roll_rate = v * (fr - br) / (2.0 * h);
      if (tipsAbout(tp, pitch_rate, o.wheelbase_m / 2.0) ||
          tipsAbout(tr, roll_rate, o.track_width_m / 2.0))
        return true;
    }
    return false;
  }

  /// The robot drove for `dt` seconds under the command v, ending at (x, y), heading yaw, in cell
  /// c: does a stall begin? Drawn by place (docs/simulation.md, "Hazards"). Each visit of a cell
  /// (the robot's centre entering it) draws a uniform u from (seed, cell, how often the cell was
  /// entered before); the visit's hazard, the sum of rate * dt over the time spent driving in it,
  /// ends in a stall when it reaches -ln(1 - u). So a crossing of the whole cell at speed v stalls
  /// with 1 - exp(-rate * cell / v), a short dither across its edge with a short crossing's
  /// chance, and two robots that cross the same cell meet the same luck.
  bool stallExposure(long c, double v, double dt, double x, double y, double yaw) {
    if (c != visit_cell) {
      visit_cell = c;
      const double u = unitOf(mix(mix(stall_key ^ static_cast<std::uint64_t>(c)) + entries[c]++));
      visit_threshold = -std::log1p(-u);
      visit_hazard = 0.0;
    }
    const double speed = std::fabs(v);
    if (speed <= 0.0 || dt <= 0.0) return false;
    double tp = 0.0, tr = 0.0;
    terrainTilt(x, y, yaw, tp, tr);
    const double slope = std::max(std::fabs(tp), std::fabs(tr));
    const double hardness =
        rough[c] + o.stall_slope_weight * std::min(1.0, slope / o.big_ramp_slope_rad);
    const double rate = o.stall_rate_per_s * o.hazard_scale * hardness *
                        std::pow(speed / o.stall_ref_speed_mps, o.stall_speed_exponent);
    if (rate <= 0.0) return false;
    visit_hazard += rate * dt;
    if (visit_hazard < visit_threshold) return false;
    visit_cell = -1;  // once freed, the robot meets the cell's next luck
    return true;
  }

  void endMission(Fate f, double at_s) {
    fate = f;
    ttl = at_s;
    if (stalled && !stalls.empty() && !stalls.back().end_s) stalls.back().end_s = t_s;
    stalled = false;
  }

  void integrateOdometry(double ds_wheel, double dth_wheel) {
    const double ds = ds_wheel * (1.0 + o.odom_trans_noise_fraction * odom_rng.normal());
    const double dth =
        dth_wheel * (1.0 + o.odom_rot_noise_fraction * odom_rng.normal()) +
        o.odom_rot_noise_rad_per_sqrt_m * std::sqrt(std::fabs(ds_wheel)) * odom_rng.normal() +
        o.odom_yaw_bias_rad_per_m * std::fabs(ds_wheel);
    const double mid = odom.yaw_rad + dth / 2.0;
    odom.x_m += ds * std::cos(mid);
    odom.y_m += ds * std::sin(mid);
    odom.yaw_rad = wrap(odom.yaw_rad + dth);
  }

  /// Moves the robot one step under (v, w) and returns the distance it moved along its
  /// heading (signed; 0 while stalled). Stall onsets are drawn by place (stallExposure); a
  /// stall stops the robot where it began.
  double move(double v, double w) {
    const double dt = o.dt_s;
    const double ds_cmd = v * dt, dth_cmd = w * dt;
    const double r_here = roughAt(pose.x_m, pose.y_m);
    if (stalled) {
      // Wheels spin in place: odometry believes it moves, the robot does not.
      integrateOdometry(ds_cmd, dth_cmd);
      if (!jam_until_s) tryEscape(v, w);  // a jam holds until its time is up
      return 0.0;
    }
    const double slip = o.slip_max_fraction * r_here * slip_rng.uniform();
    const double slip_rot = o.slip_max_fraction * r_here * slip_rng.uniform();
    const double ds = ds_cmd * (1.0 - slip), dth = dth_cmd * (1.0 - slip_rot);
    const double mid = pose.yaw_rad + dth / 2.0;
    const int n_sub =
        std::max(1, static_cast<int>(std::ceil(std::fabs(ds) / (0.5 * g.resolution_m))));
    const double t_end = t_s + dt;
    int cur = overlap(pose.x_m, pose.y_m);
    int done = 0;
    bool stall_began = false;
    double x = pose.x_m, y = pose.y_m;
    for (int k = 1; k <= n_sub; ++k) {
      const double nx = pose.x_m + ds * k / n_sub * std::cos(mid);
      const double ny = pose.y_m + ds * k / n_sub * std::sin(mid);
      const int n = overlap(nx, ny);
      if (n > 0 && n > cur) {
        out.collided = true;
        break;
      }
      cur = n;
      x = nx;
      y = ny;
      done = k;
      if (holeAt(x, y)) break;
      const long c = cellIndex(x, y);
      if (c >= 0 && stallExposure(c, v, dt / n_sub, x, y, mid)) {
        stall_began = true;
        break;
      }
    }
    const double moved = ds * done / n_sub;
    distance_m += std::fabs(moved);
    pose.x_m = x;
    pose.y_m = y;
    pose.yaw_rad = wrap(pose.yaw_rad + dth);
    // Against a wall the wheels stop: odometry counts only the free part. Caught by a stall, they
    // spin on: odometry counts the whole command.
    integrateOdometry(stall_began ? ds_cmd : ds_cmd * done / n_sub, dth_cmd);

    if (holeAt(pose.x_m, pose.y_m)) {
      endMission(Fate::kFellInHole, t_end);
      return moved;
    }
    if (stall_began) {
      stalled = true;
      stalls.push_back({t_end, std::nullopt});
    }
    return moved;
  }

  void tryEscape(double v, double w) {
    if (std::fabs(v) < o.escape_min_v_mps && std::fabs(w) < o.escape_min_omega_radps) return;
    const double speed = std::exp(-std::fabs(v) / o.escape_speed_scale_mps);
    const double rate = o.escape_rate_per_s / o.hazard_scale * speed *
                        (o.escape_variety_floor + (1.0 - o.escape_variety_floor) * variety);
    if (escape_rng.uniform() < 1.0 - std::exp(-rate * o.dt_s)) {
      stalled = false;
      stalls.back().end_s = t_s + o.dt_s;
    }
  }

  void scanHorizontal(double speed_frac, double r_here) {
    auto& s = out.scan;
    s.angle_min_rad = -o.laser_fov_rad / 2.0;
    s.angle_increment_rad = o.laser_fov_rad / (o.laser_beams - 1);
    s.range_min_m = o.laser_min_range_m;
    s.range_max_m = o.laser_range_m;
    s.sensor_in_robot = {};
    s.ranges_m.assign(o.laser_beams, std::numeric_limits<float>::infinity());
    const double z0 = groundAt(pose.x_m, pose.y_m) + o.laser_height_m;
    const double sigma = o.laser_noise_std_m + o.laser_rough_noise_std_m * r_here * speed_frac;
    for (int i = 0; i < o.laser_beams; ++i) {
      const double phi = s.angleOf(i);
      const double e = pitch_rad * h_cos_phi[i] + roll_rad * h_sin_phi[i];
      const double tan_e = std::tan(e);
      const RayHit h = cast(pose.x_m, pose.y_m, z0, pose.yaw_rad + phi, tan_e,
                            o.laser_range_m * std::cos(e), true);
      if (h.kind == RayKind::kMiss) continue;
      const double range = h.t_m / std::cos(e) + sigma * laser_rng.normal();
      if (range < o.laser_range_m) s.ranges_m[i] = static_cast<float>(std::max(0.0, range));
    }
  }

  void scanTilted() {
    auto& tw = out.tilted;
    tw.hits.clear();
    tw.no_returns.clear();
    const double z0 = groundAt(pose.x_m, pose.y_m) + o.tilted_height_m;
    tw.sensor_origin = {pose.x_m, pose.y_m, z0};
    for (const TiltedBeam& b : tilted_beams) {
      const double psi_r = b.psi_r;
      const double e = b.e0 + pitch_rad * b.cos_psi_r + roll_rad * b.sin_psi_r;
      const double tan_e = std::tan(e), psi = pose.yaw_rad + psi_r;
      const double hmax = o.tilted_range_m * std::cos(e);
      const RayHit h = cast(pose.x_m, pose.y_m, z0, psi, tan_e, hmax, true);
      if (h.kind == RayKind::kMiss) {
        tw.no_returns.push_back(
            {pose.x_m + hmax * std::cos(psi), pose.y_m + hmax * std::sin(psi), z0 + hmax * tan_e});
        continue;
      }
      const double t =
          std::max(0.0, h.t_m + o.tilted_noise_std_m * std::cos(e) * tilted_rng.normal());
      Point3d p{pose.x_m + t * std::cos(psi), pose.y_m + t * std::sin(psi), z0 + t * tan_e};
      if (h.kind == RayKind::kGroundHit)
        p.z_m += o.rubble_height_std_m * rough[h.cell] * tilted_rng.normal();
      tw.hits.push_back(p);
    }
  }

  void victimSensor() {
    out.victim_sensor_ran = true;
    out.detections.clear();
    const double range = o.victim_range_m, half_fov = o.victim_fov_rad / 2.0;
    for (const auto& v : victims) {
      const double dx = v.x_m - pose.x_m, dy = v.y_m - pose.y_m, d = std::hypot(dx, dy);
      if (d > range) continue;
      if (std::fabs(wrap(std::atan2(dy, dx) - pose.yaw_rad)) > half_fov && d > 1e-9) continue;
      if (!lineOfSight(pose.x_m, pose.y_m, v.x_m, v.y_m)) continue;
      const double q = d / range;
      const double p =
          o.victim_detect_max_prob * (1.0 - std::clamp(v.occlusion, 0.0, 1.0)) * (1.0 - q * q);
      if (victim_rng.uniform() >= p) continue;
      const double sigma = o.victim_pos_noise_std_m * (1.0 + q);
      out.detections.push_back(
          {v.id, v.x_m + sigma * victim_rng.normal(), v.y_m + sigma * victim_rng.normal(),
           std::max(0.0, v.z_m + o.victim_z_noise_std_m * victim_rng.normal())});
      reported_victims.insert(v.id);
    }
    // Clutter: mean roughness of visible floor points sampled in the field of view.
    std::vector<std::pair<double, double>> pts;
    std::vector<double> weights;
    double sum = 0.0;
    for (int k = 0; k < o.clutter_samples; ++k) {
      const double rr = range * std::sqrt(phantom_rng.uniform());
      const double a = pose.yaw_rad + (2.0 * phantom_rng.uniform() - 1.0) * half_fov;
      const double x = pose.x_m + rr * std::cos(a), y = pose.y_m + rr * std::sin(a);
      if (!floorAt(x, y) || !lineOfSight(pose.x_m, pose.y_m, x, y)) continue;
      pts.emplace_back(x, y);
      weights.push_back(roughAt(x, y));
      sum += weights.back();
    }
    const double clutter = pts.empty() ? 0.0 : sum / pts.size();
    const double lambda =
        o.false_positive_base_per_run + o.false_positive_clutter_per_run * clutter;
    const int n_fp = std::poisson_distribution<int>(lambda)(phantom_rng.engine);
    for (int k = 0; k < n_fp && !pts.empty(); ++k) {
      std::size_t pick = 0;
      if (sum > 0.0) {
        double u = phantom_rng.uniform() * sum;
        while (pick + 1 < pts.size() && u >= weights[pick]) u -= weights[pick++];
      } else {
        pick =
            std::min(pts.size() - 1, static_cast<std::size_t>(phantom_rng.uniform() * pts.size()));
      }
      const Point3d phantom{pts[pick].first, pts[pick].second,
                            o.false_positive_max_z_m * phantom_rng.uniform()};
      const int id = next_fp_id++;
      false_positives[id] = phantom;
      out.detections.push_back(
          {id, phantom.x_m + o.victim_pos_noise_std_m * phantom_rng.normal(),
           phantom.y_m + o.victim_pos_noise_std_m * phantom_rng.normal(),
           std::max(0.0, phantom.z_m + o.victim_z_noise_std_m * phantom_rng.normal())});
    }
  }
};

bool operator==(const StepOutput& a, const StepOutput& b) {
  const auto& s = a.scan;
  const auto& t = b.scan;
  return a.time_s == b.time_s && s.angle_min_rad == t.angle_min_rad &&
         s.angle_increment_rad == t.angle_increment_rad && s.range_min_m == t.range_min_m &&
         s.range_max_m == t.range_max_m && s.ranges_m == t.ranges_m &&
         s.sensor_in_robot == t.sensor_in_robot && a.tilted == b.tilted &&
         a.victim_sensor_ran == b.victim_sensor_ran && a.detections == b.detections &&
         a.collided == b.collided;
}

Simulator::Simulator(const World& world, SimOptions options, std::uint64_t seed,
                     std::vector<SimEvent> events)
    : impl_(std::make_unique<Impl>(world, options, seed, std::move(events))) {}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const StepOutput& Simulator::step(const SimCommand& command) {
  auto& m = *impl_;
  const auto& o = m.o;
  if (!std::isfinite(command.v_mps) || !std::isfinite(command.omega_radps))
    throw LogicError("Simulator::step: command (" + std::to_string(command.v_mps) + ", " +
                     std::to_string(command.omega_radps) + ") is not finite");
  m.out.collided = false;
  m.out.victim_sensor_ran = false;
  m.out.detections.clear();
  if (m.fate != Fate::kAlive) {
    m.t_s += o.dt_s;
    m.out.time_s = m.t_s;
    m.out.scan.ranges_m.clear();
    m.out.tilted = {};
    return m.out;
  }
  m.applyEvents();
  double v = std::clamp(command.v_mps, -o.max_speed_mps, o.max_speed_mps);
  double w = std::clamp(command.omega_radps, -o.max_omega_radps, o.max_omega_radps);
  if (m.battery <= 0.0) v = w = 0.0;
  const double change =
      std::min(1.0, std::fabs(v - m.prev.v_mps) / o.escape_dv_ref_mps +
                        std::fabs(w - m.prev.omega_radps) / o.escape_domega_ref_radps);
  const double alpha = std::min(1.0, o.dt_s / o.escape_variety_tau_s);
  m.variety += alpha * (change - m.variety);
  m.prev = {v, w};

  const double r_before = m.roughAt(m.pose.x_m, m.pose.y_m);
  const double x0 = m.pose.x_m, y0 = m.pose.y_m;
  const double moved = m.move(v, w);
  const double speed_frac = std::fabs(v) / o.max_speed_mps;
  if (m.fate == Fate::kAlive) {
    m.rock(speed_frac);
    if (moved != 0.0 && m.rollsOver(x0, y0, moved / o.dt_s))
      m.endMission(Fate::kRolledOver, m.t_s + o.dt_s);
  }
  if (m.fate == Fate::kAlive && m.stalled &&
      m.t_s + o.dt_s - m.stalls.back().start_s >= o.stall_unsolvable_after_s - 1e-9)
    m.endMission(Fate::kStallTimeout, m.stalls.back().start_s);

  const double wheel_m = std::fabs(v) * o.dt_s;
  m.battery =
      std::max(0.0, m.battery - o.battery_idle_per_s * o.dt_s -
                        o.battery_per_m * wheel_m * (1.0 + o.battery_rough_factor * r_before));
  m.t_s += o.dt_s;
  m.out.time_s = m.t_s;
  if (m.fate != Fate::kAlive) {
    m.out.scan.ranges_m.clear();
    m.out.tilted = {};
    return m.out;
  }

  const double r_here = m.roughAt(m.pose.x_m, m.pose.y_m);
  // A dropped-out sensor reports nothing (sensor_dropout events).
  if (m.faultAt(SimEventType::kSensorDropout, m.t_s, kSensorLaser))
    m.out.scan.ranges_m.clear();
  else
    m.scanHorizontal(speed_frac, r_here);
  if (m.faultAt(SimEventType::kSensorDropout, m.t_s, kSensorTiltedLaser))
    m.out.tilted = {};
  else
    m.scanTilted();
  if (m.t_s + 1e-9 >= m.next_victim_s) {
    if (!m.faultAt(SimEventType::kSensorDropout, m.t_s, kSensorVictim)) m.victimSensor();
    m.next_victim_s += o.victim_period_s;
  }
  return m.out;
}

PhotoResult Simulator::takePhoto(int id) {
  auto& m = *impl_;
  const Victim* victim = m.victimById(id);
  const bool is_victim = victim != nullptr;
  if (is_victim ? !m.reported_victims.count(id) : !m.false_positives.count(id))
    throw LogicError("Simulator::takePhoto: id " + std::to_string(id) +
                     " was never reported by the victim sensor");
  PhotoResult r;
  if (m.fate != Fate::kAlive) return r;
  double tx = 0, ty = 0, tz = 0, occ = 0;
  if (is_victim) {
    const auto& v = *victim;
    tx = v.x_m, ty = v.y_m, tz = v.z_m, occ = v.occlusion;
  } else {
    const auto& p = m.false_positives.at(id);
    tx = p.x_m, ty = p.y_m, tz = p.z_m;
  }
  r.distance_m = std::hypot(tx - m.pose.x_m, ty - m.pose.y_m);
  r.in_view =
      r.distance_m <= m.o.photo_max_range_m && m.lineOfSight(m.pose.x_m, m.pose.y_m, tx, ty);
  auto& photos = m.photos[id];
  const auto u01 = [&m] { return m.photo_rng.uniform(); };
  if (r.in_view) {
    const double bearing = std::atan2(m.pose.y_m - ty, m.pose.x_m - tx);
    // A false positive shows nothing: its shots have chance 0, whatever the viewpoint.
    const double q = is_victim ? m.photo.shotProbability(tz, r.distance_m) : 0.0;
    const PhotoShot shot = photos.shoot(bearing, q, occ, m.o.viewpoint_separation_rad, u01);
    r.probability = shot.probability;
    r.shows_victim = shot.shows_victim;
  } else {
    u01();  // the shot's draw, so that a photo out of view does not shift later draws
  }
  r.distinct_viewpoints = photos.distinctViewpoints();
  return r;
}

double Simulator::time() const { return impl_->t_s; }
const robot::Pose2D& Simulator::truePose() const { return impl_->pose; }
const robot::Pose2D& Simulator::odometryPose() const { return impl_->odom; }
double Simulator::groundZ() const { return impl_->groundAt(impl_->pose.x_m, impl_->pose.y_m); }
bool Simulator::stalled() const { return impl_->stalled; }
const std::vector<StallInterval>& Simulator::stalls() const { return impl_->stalls; }
bool Simulator::alive() const { return impl_->fate == Fate::kAlive; }
Fate Simulator::fate() const { return impl_->fate; }
std::optional<double> Simulator::timeToLive() const { return impl_->ttl; }
double Simulator::battery() const { return impl_->battery; }
bool Simulator::inComm() const {
  const auto& m = *impl_;
  if (m.faultAt(SimEventType::kCommBlackout, m.t_s)) return false;
  for (const auto& s : m.stations) {
    if (std::hypot(s.x_m - m.pose.x_m, s.y_m - m.pose.y_m) > s.range_m) continue;
    if (!m.o.comm_requires_line_of_sight || m.lineOfSight(m.pose.x_m, m.pose.y_m, s.x_m, s.y_m))
      return true;
  }
  return false;
}
double Simulator::distanceTravelled() const { return impl_->distance_m; }
bool Simulator::isTrueVictim(int id) const { return impl_->victimById(id) != nullptr; }
bool Simulator::isWallAt(double x_m, double y_m) const {
  const long i = impl_->cellIndex(x_m, y_m);
  return i >= 0 && impl_->block[i] == kWall;
}
const StepOutput& Simulator::lastOutput() const { return impl_->out; }
const SimOptions& Simulator::options() const { return impl_->o; }
bool Simulator::faultActive(SimEventType type) const { return impl_->faultAt(type, impl_->t_s); }
const std::vector<SimEvent>& Simulator::firedEvents() const { return impl_->fired; }

}  // namespace ctxsar::sim
