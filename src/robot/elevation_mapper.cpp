#include <octomap/OcTree.h>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/elevation_mapper.hpp>

#include <string>
#include <unordered_set>
#include "lazy_octree.hpp"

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

// An OcTreeKey packed into 48 bits (x, y, z: 16 bits each).
std::uint64_t pack(const octomap::OcTreeKey& k) {
  return (static_cast<std::uint64_t>(k[0]) << 32) | (static_cast<std::uint64_t>(k[1]) << 16) | k[2];
}
octomap::OcTreeKey unpack(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p >> 32),
                            static_cast<octomap::key_type>(p >> 16),
                            static_cast<octomap::key_type>(p));
}

// Fibonacci hashing: the top bits of key * 2^64 / golden ratio pick one of 2^(64 - shift)
// slots. (Bits 20 and up of the product, used before, depend only on the key's bits below
// them: for the tables' first sizes only on the packed z and y, so voxels differing in x alone
// collided into long probe chains.) The slots only speed up lookups; nothing depends on them.
std::size_t fibonacciSlot(std::uint64_t key, int shift) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift);
}

// The per-voxel z statistics: an open-addressing hash table (linear probing, power-of-two size,
// at most half full) from packed keys. Entries are never removed (clear() drops the table).
class ZStatTable {
 public:
  ZStat& at(std::uint64_t key) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    Slot& s = slots_[find(key)];
    if (s.key != kEmpty) return s.stat;
    s.key = key;
    ++size_;
    return s.stat;
  }
  const ZStat* get(std::uint64_t key) const {
    if (slots_.empty()) return nullptr;
    const Slot& s = slots_[find(key)];
    return s.key == kEmpty ? nullptr : &s.stat;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a 48-bit key
  struct Slot {
    std::uint64_t key = kEmpty;
    ZStat stat;
  };
  std::size_t find(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = fibonacciSlot(key, shift_);
    while (slots_[i].key != kEmpty && slots_[i].key != key) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(std::max<std::size_t>(1024, 2 * old.size()), Slot{});
    shift_ = 64 - std::countr_zero(slots_.size());
    for (const Slot& s : old)
      if (s.key != kEmpty) slots_[find(s.key)] = s;
  }
  std::vector<Slot> slots_;
  int shift_ = 64;
  std::size_t size_ = 0;
};

// OcTree::search for a run of nearby keys: the path from the root to the last key's leaf is
// kept, so the next key descends only from where the two keys' paths part (a column's next
// voxel: one or two levels instead of sixteen). Returns what search(key) returns: the leaf,
// the pruned inner node that covers it, or nullptr for unknown space.
class KeySearch {
 public:
  explicit KeySearch(const octomap::OcTree& t) : tree_(t) { path_[0] = t.getRoot(); }
  const octomap::OcTreeNode* find(const octomap::OcTreeKey& key) {
    if (path_[0] == nullptr) {
      missing_bits_ = 16;
      return nullptr;
    }
    constexpr int kDepth = 16;  // octomap::OcTree's tree_depth
    int from = 0;               // the depth from which the path must be walked again
    if (have_last_) {
      const unsigned diff =
          static_cast<unsigned>((key[0] ^ last_[0]) | (key[1] ^ last_[1]) | (key[2] ^ last_[2]));
      // The node at depth d is fixed by key bits 15 .. 16 - d: with the highest differing bit
      // b, the nodes down to depth 15 - b are shared.
      from = diff == 0 ? valid_ : std::min(valid_, kDepth - static_cast<int>(std::bit_width(diff)));
      if (diff == 0) return result_;
    }
    have_last_ = true;
    last_ = key;
    const octomap::OcTreeNode* node = path_[from];
    for (int d = from; d < kDepth; ++d) {
      const unsigned pos = octomap::computeChildIdx(key, kDepth - 1 - d);
      if (!tree_.nodeChildExists(node, pos)) {
        valid_ = d;
        result_ = tree_.nodeHasChildren(node) ? nullptr : node;
        missing_bits_ = kDepth - 1 - d;  // the absent child at depth d + 1 spans 2^(15 - d)
        return result_;
      }
      node = tree_.getNodeChild(node, pos);
      path_[d + 1] = node;
    }
    valid_ = kDepth;
    result_ = node;
    return result_;
  }
  /// After find() returned nullptr: the absent subtree around the key spans the keys that
  /// agree with it in all but their low missingBits() bits (on every axis), all of them
  /// unknown too.
  int missingBits() const { return missing_bits_; }

 private:
  const octomap::OcTree& tree_;
  std::array<const octomap::OcTreeNode*, 17> path_{};  // path_[d]: the node at depth d
  int valid_ = 0;                                      // path_[0 .. valid_] is the last key's
  bool have_last_ = false;
  octomap::OcTreeKey last_;
  const octomap::OcTreeNode* result_ = nullptr;
  int missing_bits_ = 0;
};

constexpr std::uint64_t kUpdateSeparator = ~std::uint64_t{0};  // never a 48-bit key

// A set of packed keys that remembers the insertion order: open addressing over a table that
// is reused (only the slots used are cleared), so deduplicating a sweep allocates nothing.
class KeySet {
 public:
  void clear() {
    for (const std::size_t i : used_) slots_[i] = kEmpty;
    used_.clear();
    order_.clear();
  }
  void insert(std::uint64_t key) {
    if (2 * (order_.size() + 1) > slots_.size()) grow();
    const std::size_t i = slot(key);
    if (slots_[i] == kEmpty) {
      slots_[i] = key;
      used_.push_back(i);
      order_.push_back(key);
    }
  }
  bool contains(std::uint64_t key) const { return !slots_.empty() && slots_[slot(key)] == key; }
  const std::vector<std::uint64_t>& inOrder() const { return order_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t slot(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = fibonacciSlot(key, shift_);
    while (slots_[i] != kEmpty && slots_[i] != key) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    slots_.assign(std::max<std::size_t>(4096, 2 * slots_.size()), kEmpty);
    shift_ = 64 - std::countr_zero(slots_.size());
    used_.clear();
    for (const std::uint64_t k : order_) {
      const std::size_t i = slot(k);
      slots_[i] = k;
      used_.push_back(i);
    }
  }
  std::vector<std::uint64_t> slots_;
  int shift_ = 64;
  std::vector<std::size_t> used_;     // the slots holding a key
  std::vector<std::uint64_t> order_;  // the keys in insertion order
};

// The critical cells: the sparse set (the truth, for counts and wide queries) and a bitmap over
// their bounding box (grown by a margin when a mark falls outside), for isCritical's hot path.
struct CriticalLayer {
  std::unordered_set<std::uint64_t> cells;
  std::int64_t x0 = 0, y0 = 0, w = 0, h = 0;  // the bitmap's box, in cells
  std::vector<std::uint64_t> bits;            // row-major, w * h bits
  static constexpr std::int64_t kMargin = 256;
  static constexpr std::int64_t kMaxBits = std::int64_t{1} << 28;  // 32 MB; beyond, the set

  bool test(std::int64_t ix, std::int64_t iy) const {
    const std::int64_t x = ix - x0, y = iy - y0;
    if (x < 0 || y < 0 || x >= w || y >= h) return false;
    const auto i = static_cast<std::uint64_t>(y * w + x);
    return (bits[i >> 6] >> (i & 63)) & 1U;
  }
  bool covers(std::int64_t ix, std::int64_t iy) const {
    return ix >= x0 && iy >= y0 && ix < x0 + w && iy < y0 + h;
  }
  void set(std::int64_t ix, std::int64_t iy) {
    const auto i = static_cast<std::uint64_t>((iy - y0) * w + (ix - x0));
    bits[i >> 6] |= std::uint64_t{1} << (i & 63);
  }
};

}  // namespace

struct ElevationMapper::Impl {
  explicit Impl(const ElevationMapperOptions& o) : tree(o.resolution_m) {
    tree.setProbHit(o.prob_hit);
    tree.setProbMiss(o.prob_miss);
  }
  LazyOcTree tree;
  ZStatTable z_stats;
  CriticalLayer critical;
  bool bitmap_ok = true;  // false once the critical box outgrew kMaxBits: isCritical uses the set
  // Scratch reused by every integrate() (cleared, not freed): packed keys of the sweep.
  KeySet free_keys, occupied_keys;
  std::vector<std::uint64_t> updates;  // the voxels to update: misses, kUpdateSeparator, hits
  octomap::KeyRay ray;
  // The integration throttle: the last integrated sweep's origin and heading.
  bool have_last = false;
  Point3 last_origin;
  double last_heading_rad = 0.0;
  int skipped = 0;
};

namespace {

// The critical layer's cell of a world point, and its key in the sparse set.
bool cellOf(double x_m, double y_m, double res, std::int64_t& ix, std::int64_t& iy) {
  const double fx = std::floor(x_m / res), fy = std::floor(y_m / res);
  if (!(std::fabs(fx) < 2.0e9 && std::fabs(fy) < 2.0e9)) return false;
  ix = static_cast<std::int64_t>(fx);
  iy = static_cast<std::int64_t>(fy);
  return true;
}
std::uint64_t cellKey(std::int64_t ix, std::int64_t iy) {
  const auto ux = static_cast<std::uint32_t>(ix + (1LL << 31));
  const auto uy = static_cast<std::uint32_t>(iy + (1LL << 31));
  return (static_cast<std::uint64_t>(ux) << 32) | uy;
}

}  // namespace

ElevationMapper::ElevationMapper(ElevationMapperOptions options) : options_(options) {
  const auto& o = options_;
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(pos(o.resolution_m) && o.resolution_m >= 0.01 && o.resolution_m <= 1.0, "resolution_m",
          o.resolution_m, "in [0.01, 1]");
  require(
      o.ray_mode == ElevationRayMode::kEndpointsOnly || o.ray_mode == ElevationRayMode::kShortRays,
      "ray_mode", static_cast<double>(o.ray_mode), "kEndpointsOnly or kShortRays");
  require(pos(o.short_ray_m) && o.short_ray_m <= 100.0, "short_ray_m", o.short_ray_m,
          "in (0, 100]");
  require(std::isfinite(o.prob_hit) && o.prob_hit > 0.5 && o.prob_hit < 1.0, "prob_hit", o.prob_hit,
          "in (0.5, 1)");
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
  require(std::isfinite(o.step_big_m) && o.step_big_m > o.step_small_m, "step_big_m", o.step_big_m,
          "a finite value > step_small_m");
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
  require(nonneg(o.min_travel_m) && o.min_travel_m <= 10.0, "min_travel_m", o.min_travel_m,
          "in [0, 10]");
  require(nonneg(o.min_turn_rad) && o.min_turn_rad <= M_PI, "min_turn_rad", o.min_turn_rad,
          "in [0, pi]");
  require(o.max_skipped_sweeps >= 0 && o.max_skipped_sweeps <= 1000, "max_skipped_sweeps",
          o.max_skipped_sweeps, "in [0, 1000]");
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
                      std::string("TiltedScanCloud.") + what + "[" + std::to_string(i) + "] = (" +
                          std::to_string(p.x_m) + ", " + std::to_string(p.y_m) + ", " +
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

  // The throttle: a sweep taken from (almost) where the last integrated one was, looking the
  // same way, sees the same voxels again; it is skipped, up to max_skipped_sweeps in a row.
  const auto& opt = options_;
  auto& im = *impl_;
  double hx = 0.0, hy = 0.0;  // mean horizontal beam direction: the sweep's heading
  auto addDirection = [&](const Point3& p) {
    const double dx = p.x_m - o.x_m, dy = p.y_m - o.y_m, len = std::hypot(dx, dy);
    if (len > 1e-9) hx += dx / len, hy += dy / len;
  };
  for (const Point3& p : cloud.hits) addDirection(p);
  for (const Point3& p : cloud.no_returns) addDirection(p);
  const double heading = std::atan2(hy, hx);
  if (im.have_last && im.skipped < opt.max_skipped_sweeps) {
    const double moved = std::sqrt((o.x_m - im.last_origin.x_m) * (o.x_m - im.last_origin.x_m) +
                                   (o.y_m - im.last_origin.y_m) * (o.y_m - im.last_origin.y_m) +
                                   (o.z_m - im.last_origin.z_m) * (o.z_m - im.last_origin.z_m));
    const double turned = std::fabs(std::remainder(heading - im.last_heading_rad, 2.0 * M_PI));
    if (moved + 1e-9 < opt.min_travel_m && turned + 1e-9 < opt.min_turn_rad) {
      ++im.skipped;
      return false;
    }
  }
  im.have_last = true;
  im.last_origin = o;
  im.last_heading_rad = heading;
  im.skipped = 0;

  // Keys are collected packed and deduplicated: each voxel is updated once per sweep, a hit
  // winning over a miss (insertPointCloud's rule), in the order the beams first reach them.
  auto& free_keys = im.free_keys;
  auto& occupied_keys = im.occupied_keys;
  free_keys.clear();
  occupied_keys.clear();
  const octomap::point3d origin(static_cast<float>(o.x_m), static_cast<float>(o.y_m),
                                static_cast<float>(o.z_m));
  const bool rays = opt.ray_mode == ElevationRayMode::kShortRays;
  auto clearTail = [&](const Point3& p) {
    const octomap::point3d end(static_cast<float>(p.x_m), static_cast<float>(p.y_m),
                               static_cast<float>(p.z_m));
    octomap::point3d start = origin;
    const octomap::point3d d = end - origin;
    const double len = d.norm();
    if (len > opt.short_ray_m) {
      start = end - d * static_cast<float>(opt.short_ray_m / len);
    }
    if (t.computeRayKeys(start, end, im.ray)) {
      for (const auto& k : im.ray) free_keys.insert(pack(k));
    }
  };
  for (const Point3& p : cloud.hits) {
    t.coordToKeyChecked(p.x_m, p.y_m, p.z_m, key);
    if (rays) clearTail(p);
    const std::uint64_t packed = pack(key);
    occupied_keys.insert(packed);
    ZStat& st = im.z_stats.at(packed);
    if (st.count >= kZStatCap) {
      st.sum_m *= 0.5;
      st.count /= 2;
    }
    st.sum_m += p.z_m;
    ++st.count;
  }
  if (rays) {
    for (const Point3& p : cloud.no_returns) clearTail(p);
  }
  // OcTree::updateNode first searches the voxel and leaves it alone when it is already clamped
  // in the update's direction. The same test is made here, before any update, with a search
  // that reuses the path of the previous key (a beam's keys are neighbours): clamped voxels —
  // most of them once an area has been seen a few times — then cost a step or two of a descent
  // instead of two full ones. Testing before updating gives the same answers, since updating
  // one voxel never changes another voxel's value.
  auto& updates = im.updates;  // keys still to update, in order; a separator ends the misses
  updates.clear();
  {
    KeySearch search(t);
    const float clamp_min = t.getClampingThresMinLog(), clamp_max = t.getClampingThresMaxLog();
    for (const std::uint64_t k : free_keys.inOrder()) {
      if (occupied_keys.contains(k)) continue;
      const octomap::OcTreeNode* n = search.find(unpack(k));
      if (n == nullptr || n->getLogOdds() > clamp_min) updates.push_back(k);
    }
    updates.push_back(kUpdateSeparator);
    for (const std::uint64_t k : occupied_keys.inOrder()) {
      const octomap::OcTreeNode* n = search.find(unpack(k));
      if (n == nullptr || n->getLogOdds() < clamp_max) updates.push_back(k);
    }
  }
  bool occupied = false;
  for (const std::uint64_t k : updates) {
    if (k == kUpdateSeparator) {
      occupied = true;
      continue;
    }
    if (opt.eager_octree) {
      t.updateNode(unpack(k), occupied);
    } else {
      t.updateLeaf(unpack(k), occupied);
    }
  }
  return true;
}

namespace {

// One column of the OcTree read as ground: the top occupied voxel in the band, or missing
// ground (no occupied voxel, but free space seen well below the floor), or unknown.
ColumnState readColumn(const octomap::OcTree& t, KeySearch& search, const ZStatTable& z_stats,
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
    const octomap::OcTreeNode* n = search.find(k);
    if (n != nullptr) {
      if (t.isNodeOccupied(n)) {
        const ZStat* st = z_stats.get(pack(k));
        z_m = (st != nullptr && st->count > 0) ? st->sum_m / st->count : t.keyToCoord(k.k[2]);
        return ColumnState::kGround;
      }
      if (t.keyToCoord(k.k[2]) + half <= free_limit) free_below = true;
    } else {
      // Unknown, and so is the rest of the absent subtree below this voxel in the column:
      // go on from its lowest voxel (reading them one by one changed nothing).
      const unsigned low = kz & ~((1u << search.missingBits()) - 1u);
      kz = std::max(low, static_cast<unsigned>(bottom[2]));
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
  KeySearch search(impl_->tree);
  return readColumn(impl_->tree, search, impl_->z_stats, options_, x_m, y_m, floor_z_m, z_m) ==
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
  KeySearch search(impl_->tree);
  for (int b = 0; b < bins; ++b) {
    const double along = o.corridor_start_m + (b + 0.5) * bin_m;
    for (int l = 0; l < lanes; ++l) {
      const double across = -o.corridor_half_width_m + (l + 0.5) * lane_m;
      Sample& smp = at(b, l);
      smp.x_m = robot_pose.x_m + c * along - s * across;
      smp.y_m = robot_pose.y_m + s * along + c * across;
      double z = 0.0;
      smp.state = readColumn(impl_->tree, search, impl_->z_stats, o, smp.x_m, smp.y_m, floor_z, z);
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
    const double d =
        known(i) && known(i + kStepSpanBins) ? profile[i + kStepSpanBins] - profile[i] : 0.0;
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
    const bool flat_before = known(run.first + 1) && std::fabs(profile[run.first + 1] -
                                                               profile[run.first]) < o.step_small_m;
    const bool flat_after = known(run.last + kStepSpanBins - 1) &&
                            std::fabs(profile[run.last + kStepSpanBins] -
                                      profile[run.last + kStepSpanBins - 1]) < o.step_small_m;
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
  detections_.small_ramp =
      !detections_.big_ramp && (slope >= o.small_ramp_slope_deg || step >= o.step_small_m - eps);
  return detections_;
}

void ElevationMapper::markCritical(double x_m, double y_m) {
  std::int64_t ix = 0, iy = 0;
  if (!cellOf(x_m, y_m, options_.resolution_m, ix, iy)) return;
  auto& cl = impl_->critical;
  if (!cl.cells.insert(cellKey(ix, iy)).second || !impl_->bitmap_ok) return;
  if (!cl.covers(ix, iy)) {
    // Grow the bitmap's box to hold the new cell with a margin, and refill it from the set.
    const std::int64_t m = CriticalLayer::kMargin;
    const std::int64_t x0 = cl.w == 0 ? ix - m : std::min(cl.x0, ix - m);
    const std::int64_t y0 = cl.h == 0 ? iy - m : std::min(cl.y0, iy - m);
    const std::int64_t x1 = cl.w == 0 ? ix + m : std::max(cl.x0 + cl.w - 1, ix + m);
    const std::int64_t y1 = cl.h == 0 ? iy + m : std::max(cl.y0 + cl.h - 1, iy + m);
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > CriticalLayer::kMaxBits) {
      impl_->bitmap_ok = false;  // marks spread over kilometres: the set answers alone
      cl.bits.clear();
      cl.bits.shrink_to_fit();
      cl.w = cl.h = 0;
      return;
    }
    cl.x0 = x0, cl.y0 = y0, cl.w = x1 - x0 + 1, cl.h = y1 - y0 + 1;
    cl.bits.assign(static_cast<std::size_t>((cl.w * cl.h + 63) / 64), 0);
    for (const std::uint64_t k : cl.cells) {
      cl.set(static_cast<std::int64_t>(k >> 32) - (1LL << 31),
             static_cast<std::int64_t>(k & 0xffffffffULL) - (1LL << 31));
    }
    return;
  }
  cl.set(ix, iy);
}

bool ElevationMapper::isCritical(double x_m, double y_m) const {
  const auto& cl = impl_->critical;
  if (cl.cells.empty() || !std::isfinite(x_m) || !std::isfinite(y_m)) return false;
  std::int64_t ix = 0, iy = 0;
  if (!cellOf(x_m, y_m, options_.resolution_m, ix, iy)) return false;
  if (impl_->bitmap_ok) return cl.test(ix, iy);
  return cl.cells.count(cellKey(ix, iy)) > 0;
}

std::vector<std::pair<double, double>> ElevationMapper::criticalNear(double x_m, double y_m,
                                                                     double radius_m) const {
  std::vector<std::pair<double, double>> out;
  const auto& cells = impl_->critical.cells;
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !(radius_m >= 0.0) || cells.empty()) {
    return out;
  }
  const double res = options_.resolution_m;
  const double r2 = radius_m * radius_m;
  auto consider = [&](std::int64_t ix, std::int64_t iy) {
    const std::pair<double, double> p{(static_cast<double>(ix) + 0.5) * res,
                                      (static_cast<double>(iy) + 0.5) * res};
    const double dx = p.first - x_m, dy = p.second - y_m;
    if (dx * dx + dy * dy <= r2) out.push_back(p);
  };
  const double side = 2.0 * radius_m / res + 2.0;
  std::int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (std::isfinite(radius_m) && side * side < static_cast<double>(cells.size()) &&
      cellOf(x_m - radius_m, y_m - radius_m, res, x0, y0) &&
      cellOf(x_m + radius_m, y_m + radius_m, res, x1, y1)) {
    for (std::int64_t ix = x0; ix <= x1; ++ix) {
      for (std::int64_t iy = y0; iy <= y1; ++iy) {
        const bool marked =
            impl_->bitmap_ok ? impl_->critical.test(ix, iy) : cells.count(cellKey(ix, iy)) > 0;
        if (marked) consider(ix, iy);
      }
    }
  } else {
    for (const std::uint64_t key : cells) {
      consider(static_cast<std::int64_t>(key >> 32) - (1LL << 31),
               static_cast<std::int64_t>(key & 0xffffffffULL) - (1LL << 31));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t ElevationMapper::criticalCount() const { return impl_->critical.cells.size(); }

std::size_t ElevationMapper::octreeLeafCount() const { return impl_->tree.getNumLeafNodes(); }

void ElevationMapper::clear() {
  impl_ = std::make_unique<Impl>(options_);
  detections_ = {};
}

}  // namespace ctxsar::robot
