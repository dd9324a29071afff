#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/frontier_explorer.hpp>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

namespace ctxsar::robot {
namespace {

// Wavefront costs in tenths of a cell: 10 straight, 14 diagonal (octile distance, < 1% off
// the Euclidean √2) so Dial's bucket queue needs only 15 buckets.
constexpr std::uint32_t kStraight = 10;
constexpr std::uint32_t kDiagonal = 14;
constexpr std::uint32_t kBuckets = kDiagonal + 1;
static_assert(kBuckets == 15, "FrontierExplorer::buckets_ holds 15 buckets");
constexpr std::uint32_t kInf = std::numeric_limits<std::uint32_t>::max();

// A window cell's class and marks (FrontierExplorer::cls_), one byte per cell.
constexpr std::uint8_t kOutside = 0;      // beyond the grid's border
constexpr std::uint8_t kFreeC = 1;        // 0..50
constexpr std::uint8_t kUnknownC = 2;     // < 0
constexpr std::uint8_t kOccupiedC = 4;    // > 50
constexpr std::uint8_t kTightC = 8;       // within min_clearance_m of an occupied cell
constexpr std::uint8_t kFrontierC = 32;   // a frontier cell of this cycle
constexpr std::uint8_t kClusteredC = 64;  // already in a cluster
static_assert(kOccupiedC << 1 == kTightC);

constexpr std::uint8_t classOf(std::int8_t v) {
  return v < 0 ? kUnknownC : (v <= 50 ? kFreeC : kOccupiedC);
}

// classOf for every byte value, indexed by the byte as unsigned: one load per cell instead of
// two comparisons and their branches.
constexpr std::array<std::uint8_t, 256> kClassOf = [] {
  std::array<std::uint8_t, 256> t{};
  for (int b = 0; b < 256; ++b)
    t[b] = classOf(static_cast<std::int8_t>(static_cast<std::uint8_t>(b)));
  return t;
}();

// Widens [x0, x1] x [y0, y1] to hold every cell of the grid that is not unknown. Reads the grid
// eight cells at a time (a run of unknown cells is a run of 0xff bytes); values below -1 are
// unknown too and may widen the box a little, which is harmless.
void knownBox(const std::int8_t* v, int w, int h, int& x0, int& x1, int& y0, int& y1) {
  const std::uint64_t all_unknown = ~std::uint64_t{0};
  for (int y = 0; y < h; ++y) {
    const std::int8_t* row = v + static_cast<std::size_t>(y) * w;
    int first = w, last = -1;
    int x = 0;
    for (; x + 8 <= w; x += 8) {
      std::uint64_t word;
      std::memcpy(&word, row + x, 8);
      word ^= all_unknown;
      if (word == 0) continue;
      if constexpr (std::endian::native == std::endian::little) {
        first = std::min(first, x + std::countr_zero(word) / 8);
        last = x + 7 - std::countl_zero(word) / 8;
      } else {
        first = std::min(first, x + std::countl_zero(word) / 8);
        last = x + 7 - std::countr_zero(word) / 8;
      }
    }
    for (; x < w; ++x) {
      if (row[x] != -1) first = std::min(first, x), last = x;
    }
    if (last < 0) continue;
    y0 = std::min(y0, y), y1 = std::max(y1, y);
    x0 = std::min(x0, first), x1 = std::max(x1, last);
  }
}

// t[i] |= kTightC where o[i] is occupied, for i < count; eight cells per step (o and t do not
// overlap).
void dilateRow(std::uint8_t* t, const std::uint8_t* o, int count) {
  constexpr std::uint64_t kOccupiedBytes = 0x0101010101010101ULL * kOccupiedC;
  int i = 0;
  for (; i + 8 <= count; i += 8) {
    std::uint64_t tw, ow;
    std::memcpy(&tw, t + i, 8);
    std::memcpy(&ow, o + i, 8);
    tw |= (ow & kOccupiedBytes) << 1;  // kOccupiedC << 1 == kTightC: no carry between bytes
    std::memcpy(t + i, &tw, 8);
  }
  for (; i < count; ++i) t[i] |= static_cast<std::uint8_t>((o[i] & kOccupiedC) << 1);
}

void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw LogicError("FrontierExplorerOptions." + std::string(field) + " = " +
                     std::to_string(value) + ": expected " + expected);
  }
}

double clamp01(double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0; }

}  // namespace

FrontierTerms aprioriTerms(const world::AprioriMap& map) {
  FrontierTerms t;
  t.mobility_cost = [&map](double x_m, double y_m) {
    return mobilityCostOf(map.mobilityAt(x_m, y_m));
  };
  t.victim_value = [&map](double x_m, double y_m) {
    return victimValueOf(map.victimsAt(x_m, y_m));
  };
  return t;
}

FrontierExplorer::FrontierExplorer(FrontierExplorerOptions options, FrontierTerms terms)
    : options_(options), terms_(std::move(terms)) {
  const auto& o = options_;
  require(std::isfinite(o.min_frontier_length_m) && o.min_frontier_length_m >= 0.0,
          "min_frontier_length_m", o.min_frontier_length_m, "a finite value >= 0");
  require(std::isfinite(o.distance_normaliser_m) && o.distance_normaliser_m > 0.0,
          "distance_normaliser_m", o.distance_normaliser_m, "a finite value > 0");
  require(std::isfinite(o.id_match_radius_m) && o.id_match_radius_m >= 0.0, "id_match_radius_m",
          o.id_match_radius_m, "a finite value >= 0");
  require(std::isfinite(o.default_blacklist_radius_m) && o.default_blacklist_radius_m > 0.0,
          "default_blacklist_radius_m", o.default_blacklist_radius_m, "a finite value > 0");
  require(std::isfinite(o.min_clearance_m) && o.min_clearance_m >= 0.0 && o.min_clearance_m <= 10.0,
          "min_clearance_m", o.min_clearance_m, "in [0, 10]");
  require(o.max_samples_per_frontier >= 1, "max_samples_per_frontier",
          static_cast<double>(o.max_samples_per_frontier), ">= 1");
}

void FrontierExplorer::setParams(const FrontierExplorerParams& p) {
  auto check = [](double w, const char* name) {
    if (!std::isfinite(w) || w < 0.0) {
      throw LogicError("FrontierExplorerParams." + std::string(name) + " = " + std::to_string(w) +
                       ": expected a finite weight >= 0");
    }
  };
  check(p.mob_weight, "mob_weight");
  check(p.vict_weight, "vict_weight");
  check(p.dist_weight, "dist_weight");
  params_ = p;
}

const Frontier* FrontierExplorer::goal() const {
  return result_.goal ? &result_.frontiers[*result_.goal] : nullptr;
}

void FrontierExplorer::blacklist(double x_m, double y_m, double radius_m) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(radius_m)) {
    throw LogicError("FrontierExplorer::blacklist: expected a finite position and radius");
  }
  blacklist_.push_back({x_m, y_m, radius_m > 0.0 ? radius_m : options_.default_blacklist_radius_m});
}

bool FrontierExplorer::blacklist(FrontierId id, double radius_m) {
  for (const Frontier& f : result_.frontiers) {
    if (f.id == id) {
      blacklist(f.goal_x_m, f.goal_y_m, radius_m);
      return true;
    }
  }
  return false;
}

bool FrontierExplorer::isBlacklisted(const Frontier& f) const {
  for (const Disc& d : blacklist_) {
    const double r2 = d.radius_m * d.radius_m;
    const double g2 =
        (f.goal_x_m - d.x_m) * (f.goal_x_m - d.x_m) + (f.goal_y_m - d.y_m) * (f.goal_y_m - d.y_m);
    const double c2 = (f.centroid_x_m - d.x_m) * (f.centroid_x_m - d.x_m) +
                      (f.centroid_y_m - d.y_m) * (f.centroid_y_m - d.y_m);
    if (g2 <= r2 || c2 <= r2) return true;
  }
  return false;
}

void FrontierExplorer::assignIds(std::vector<Frontier>& fresh, int w, int h) {
  const std::vector<Frontier>& old = result_.frontiers;
  std::vector<FrontierId> assigned(fresh.size(), 0);
  std::vector<bool> old_taken(old.size(), false);

  // 1. Shared cells: a frontier the robot has not looked at keeps most of its cells. Each old
  // frontier's cells are stamped with its index + 1 in a grid-sized array (clusters are
  // disjoint: a cell has one owner at most), the fresh cells read it, and the stamps are wiped
  // again, so the array is all zeros between calls. An old cell off this grid (its geometry
  // changed) can share no fresh cell.
  owner_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  const auto slot = [&](const world::Cell& c) -> std::uint32_t* {
    if (c.ix < 0 || c.iy < 0 || c.ix >= w || c.iy >= h) return nullptr;
    return &owner_[static_cast<std::size_t>(c.iy) * static_cast<std::size_t>(w) +
                   static_cast<std::size_t>(c.ix)];
  };
  const auto stamp = [&](bool on) {
    for (std::size_t k = 0; k < old.size(); ++k)
      for (const world::Cell& c : old[k].cells)
        if (std::uint32_t* o = slot(c)) *o = on ? static_cast<std::uint32_t>(k + 1) : 0;
  };
  struct Wipe {
    const decltype(stamp)& f;
    ~Wipe() { f(false); }
  };
  stamp(true);
  const Wipe wipe{stamp};
  std::vector<std::tuple<std::size_t, std::size_t, std::size_t>>
      votes;  // (shared cells, fresh, old)
  std::vector<std::uint32_t> hits;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    hits.clear();
    for (const world::Cell& c : fresh[i].cells)
      if (const std::uint32_t* o = slot(c); o && *o != 0) hits.push_back(*o - 1);
    std::sort(hits.begin(), hits.end());
    for (std::size_t a = 0; a < hits.size();) {
      std::size_t b = a;
      while (b < hits.size() && hits[b] == hits[a]) ++b;
      votes.emplace_back(b - a, i, hits[a]);
      a = b;
    }
  }
  std::sort(votes.begin(), votes.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::make_pair(std::get<1>(a), std::get<2>(a)) <
           std::make_pair(std::get<1>(b), std::get<2>(b));
  });
  for (const auto& [n, i, k] : votes) {
    if (assigned[i] != 0 || old_taken[k]) continue;
    assigned[i] = old[k].id;
    old_taken[k] = true;
  }

  // 2. Nearby centroids: a frontier that receded as the robot scanned it.
  std::vector<std::tuple<double, std::size_t, std::size_t>> near;
  const double r2 = options_.id_match_radius_m * options_.id_match_radius_m;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    if (assigned[i] != 0) continue;
    for (std::size_t k = 0; k < old.size(); ++k) {
      if (old_taken[k]) continue;
      const double dx = fresh[i].centroid_x_m - old[k].centroid_x_m,
                   dy = fresh[i].centroid_y_m - old[k].centroid_y_m;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r2) near.emplace_back(d2, i, k);
    }
  }
  std::sort(near.begin(), near.end());
  for (const auto& [d2, i, k] : near) {
    if (assigned[i] != 0 || old_taken[k]) continue;
    assigned[i] = old[k].id;
    old_taken[k] = true;
  }

  for (std::size_t i = 0; i < fresh.size(); ++i)
    fresh[i].id = assigned[i] != 0 ? assigned[i] : next_id_++;
}

const ExplorationResult& FrontierExplorer::update(const world::OccupancyGrid& map, double robot_x_m,
                                                  double robot_y_m,
                                                  const world::CellBox* known_bound) {
  const world::GridGeometry& g = map.geometry;
  const std::size_t n = static_cast<std::size_t>(std::max(0, g.width)) *
                        static_cast<std::size_t>(std::max(0, g.height));
  // 3e8 cells keeps every index and every octile distance (<= 14 per cell) in 32 bits.
  if (map.data.size() != n || !(g.resolution_m > 0.0) || n > 300'000'000) {
    throw LogicError("FrontierExplorer::update: map has " + std::to_string(map.data.size()) +
                     " cells, geometry " + std::to_string(g.width) + " x " +
                     std::to_string(g.height) + " at resolution " + std::to_string(g.resolution_m) +
                     " m");
  }
  ExplorationResult out;

  const double fx = std::floor((robot_x_m - g.origin_x_m) / g.resolution_m);
  const double fy = std::floor((robot_y_m - g.origin_y_m) / g.resolution_m);
  const bool on_grid =
      std::isfinite(fx) && std::isfinite(fy) && fx >= 0 && fy >= 0 && fx < g.width && fy < g.height;
  const int w = g.width, h = g.height;

  // The work is confined to a window: the box of the cells that are not unknown (and the
  // robot's cell), plus a margin of one cell. Outside the box everything is unknown, so the
  // wave (which only enters free cells) never leaves it, and every cell the frontier test and
  // the clearance test read is inside the window. Window cells outside the grid are kOutside:
  // neither free, nor unknown, nor occupied (the border is not a frontier).
  std::vector<std::uint32_t>& frontier_cells = frontier_cells_;  // wavefront order, window index
  frontier_cells.clear();
  int bx0 = 0, by0 = 0, lw = 0;  // window origin (grid cell of window cell 0) and width
  const auto toGrid = [&](std::uint32_t li) {
    return world::Cell{bx0 + static_cast<int>(li % static_cast<std::uint32_t>(lw)),
                       by0 + static_cast<int>(li / static_cast<std::uint32_t>(lw))};
  };
  if (on_grid) {
    const int sx = static_cast<int>(fx), sy = static_cast<int>(fy);
    const std::int8_t* v = map.data.data();
    int kx0 = sx, kx1 = sx, ky0 = sy, ky1 = sy;
    if (known_bound == nullptr) {
      knownBox(v, w, h, kx0, kx1, ky0, ky1);
    } else if (!known_bound->empty()) {
      // Clipped to the grid. A looser box than knownBox()'s only costs more: every result
      // reads cells by their grid position, and none depends on where the window begins.
      kx0 = std::min(kx0, std::max(0, known_bound->min_ix));
      kx1 = std::max(kx1, std::min(w - 1, known_bound->max_ix));
      ky0 = std::min(ky0, std::max(0, known_bound->min_iy));
      ky1 = std::max(ky1, std::min(h - 1, known_bound->max_iy));
    }
    bx0 = kx0 - 1, by0 = ky0 - 1;
    lw = kx1 - kx0 + 3;
    const int lh = ky1 - ky0 + 3;
    const std::size_t ln = static_cast<std::size_t>(lw) * static_cast<std::size_t>(lh);
    cls_.assign(ln, kOutside);
    std::uint8_t* c = cls_.data();
    for (int ly = 0; ly < lh; ++ly) {
      const int y = by0 + ly;
      if (y < 0 || y >= h) continue;
      const int x0 = std::max(0, bx0), x1 = std::min(w, bx0 + lw);  // grid columns [x0, x1)
      const std::int8_t* row = v + static_cast<std::size_t>(y) * w;
      std::uint8_t* out_row = c + static_cast<std::size_t>(ly) * lw - bx0;
      for (int x = x0; x < x1; ++x) out_row[x] = kClassOf[static_cast<std::uint8_t>(row[x])];
    }
    // Clearance: a free cell is tight when an occupied cell lies within reach (centre to
    // centre, min_clearance_m + half a cell, in cells): the occupied cells dilated by the disc.
    // Occupied cells are known, hence inside the window, so clipping the shifts to the window
    // loses none.
    const double reach = (options_.min_clearance_m + 0.5 * g.resolution_m) / g.resolution_m;
    if (options_.min_clearance_m > 0.0) {
      occ_.assign(cls_.begin(), cls_.end());  // the classes before any kTightC is set
      const std::uint8_t* o = occ_.data();
      const int rc = static_cast<int>(std::ceil(reach));
      for (int dy = -rc; dy <= rc; ++dy) {
        for (int dx = -rc; dx <= rc; ++dx) {
          if ((dx == 0 && dy == 0) || !(dx * dx + dy * dy < reach * reach)) continue;
          const int lx0 = std::max(0, -dx), lx1 = std::min(lw, lw - dx);
          if (lx1 <= lx0) continue;
          for (int ly = std::max(0, -dy); ly < std::min(lh, lh - dy); ++ly) {
            const std::size_t row = static_cast<std::size_t>(ly) * lw;
            dilateRow(c + row + lx0, o + row + static_cast<std::ptrdiff_t>(dy) * lw + dx + lx0,
                      lx1 - lx0);
          }
        }
      }
    }
    // kInf is all one bits: filled as bytes, because GCC -O2 leaves std::fill of 32-bit words
    // a scalar loop (one store per cell; the window has up to a million cells).
    static_assert(kInf == 0xffffffffu);
    if (dist_.size() < ln) dist_.resize(ln);
    std::uint32_t* dist = dist_.data();
    std::memset(dist, 0xff, ln * sizeof(std::uint32_t));

    // Tight cells stay passable while the wave is within this of the start (tenths of a cell).
    const auto escape = static_cast<std::uint32_t>(std::ceil((reach + 1.0) * kStraight));
    const auto start = static_cast<std::uint32_t>((sy - by0) * lw + (sx - bx0));
    const auto uw = static_cast<std::uint32_t>(lw);
    // Dial's buckets: bucket k holds fill[k] entries; buckets_[k].size() is only its capacity,
    // grown before a step can need more, so a push is a store through a pointer.
    std::array<std::size_t, kBuckets> fill{};
    if (buckets_[0].empty()) buckets_[0].resize(1);
    dist[start] = 0;
    buckets_[0][0] = start;
    fill[0] = 1;
    std::size_t pending = 1;
    for (std::uint32_t d = 0; pending > 0; ++d) {
      const std::uint32_t here = d % kBuckets;
      const std::size_t m = fill[here];
      if (m == 0) continue;
      const std::uint32_t* const bucket = buckets_[here].data();
      // Relaxing from distance d pushes straight moves to d + 10 and diagonal ones to d + 14,
      // at most four of each per entry, never into this bucket.
      const std::uint32_t sk = (d + kStraight) % kBuckets, dk = (d + kDiagonal) % kBuckets;
      for (const std::uint32_t t : {sk, dk}) {
        auto& b = buckets_[t];
        if (b.size() < fill[t] + 4 * m) b.resize(std::max(2 * b.size(), fill[t] + 4 * m));
      }
      std::uint32_t* const s_begin = buckets_[sk].data() + fill[sk];
      std::uint32_t* const d_begin = buckets_[dk].data() + fill[dk];
      std::uint32_t* s_end = s_begin;
      std::uint32_t* d_end = d_begin;
      // Passable: free, and not tight once the wave is beyond the escape distance.
      const std::uint8_t blocking = d < escape ? 0 : kTightC;
      for (std::size_t b = 0; b < m; ++b) {
        const std::uint32_t u = bucket[b];
        if (dist[u] != d) continue;  // stale entry
        ++out.cells_visited;
        // Every window cell the wave settles has its 8 neighbours in the window: the start
        // is inside the box, and the wave enters only free cells, which are inside the box.
        const std::uint8_t cl = c[u - 1], cr = c[u + 1], cd = c[u - uw], cu = c[u + uw];
        if ((c[u] & kFreeC) && ((cl | cr | cd | cu) & kUnknownC)) {
          c[u] |= kFrontierC;
          frontier_cells.push_back(u);
        }
        const std::uint32_t ds = d + kStraight, dd = d + kDiagonal;
        auto straight = [&](std::uint32_t nb) __attribute__((always_inline)) {
          if (ds >= dist[nb]) return;
          dist[nb] = ds;
          *s_end++ = nb;
        };
        auto diagonal = [&](std::uint32_t nb) __attribute__((always_inline)) {
          if (dd >= dist[nb]) return;
          dist[nb] = dd;
          *d_end++ = nb;
        };
        const auto pass = [blocking](std::uint8_t k) {
          return (k & (kFreeC | blocking)) == kFreeC;
        };
        const bool fl = pass(cl), fr = pass(cr), fd = pass(cd), fu = pass(cu);
        if (fl) straight(u - 1);
        if (fr) straight(u + 1);
        if (fd) straight(u - uw);
        if (fu) straight(u + uw);
        // Diagonals only between two free orthogonal cells: a Bresenham-drawn diagonal wall
        // is 8-connected, and cutting its corners would leak the wavefront through it.
        if (fl && fd && pass(c[u - uw - 1])) diagonal(u - uw - 1);
        if (fr && fd && pass(c[u - uw + 1])) diagonal(u - uw + 1);
        if (fl && fu && pass(c[u + uw - 1])) diagonal(u + uw - 1);
        if (fr && fu && pass(c[u + uw + 1])) diagonal(u + uw + 1);
      }
      const auto pushed_s = static_cast<std::size_t>(s_end - s_begin);
      const auto pushed_d = static_cast<std::size_t>(d_end - d_begin);
      fill[sk] += pushed_s;
      fill[dk] += pushed_d;
      fill[here] = 0;
      pending = pending - m + pushed_s + pushed_d;
    }
  }
  out.frontier_cells = frontier_cells.size();

  // Clustering: 8-connected components of frontier cells, seeded in wavefront order. Frontier
  // cells are free, so their 8 neighbours are in the window.
  const std::size_t min_cells = static_cast<std::size_t>(
      std::max(1.0, std::ceil(options_.min_frontier_length_m / g.resolution_m - 1e-9)));
  std::vector<Frontier> fresh;
  std::vector<std::uint32_t>& stack = stack_;
  std::vector<std::uint32_t>& members = members_;
  std::uint8_t* c = cls_.data();
  const auto uw = static_cast<std::uint32_t>(lw);
  const std::uint32_t around[8] = {uw + 1, uw, uw - 1, 1, 1, uw - 1, uw, uw + 1};
  for (const std::uint32_t seed : frontier_cells) {
    if (c[seed] & kClusteredC) continue;
    members.clear();
    stack.assign(1, seed);
    c[seed] |= kClusteredC;
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      members.push_back(u);
      for (int k = 0; k < 8; ++k) {
        const std::uint32_t nb = k < 4 ? u - around[k] : u + around[k];
        if ((c[nb] & (kFrontierC | kClusteredC)) == kFrontierC) {
          c[nb] |= kClusteredC;
          stack.push_back(nb);
        }
      }
    }
    if (members.size() < min_cells) continue;
    // Row-major (window and grid orders agree): independent of the fill order.
    std::sort(members.begin(), members.end());
    Frontier f;
    f.size_cells = members.size();
    f.cells.reserve(members.size());
    double sx = 0.0, sy = 0.0;
    for (const std::uint32_t u : members) {
      const world::Cell cell = toGrid(u);
      f.cells.push_back(cell);
      sx += g.origin_x_m + (cell.ix + 0.5) * g.resolution_m;
      sy += g.origin_y_m + (cell.iy + 0.5) * g.resolution_m;
    }
    f.centroid_x_m = sx / static_cast<double>(members.size());
    f.centroid_y_m = sy / static_cast<double>(members.size());
    double best = std::numeric_limits<double>::infinity();
    std::size_t goal_k = 0;
    for (std::size_t k = 0; k < f.cells.size(); ++k) {
      const double cx = g.origin_x_m + (f.cells[k].ix + 0.5) * g.resolution_m;
      const double cy = g.origin_y_m + (f.cells[k].iy + 0.5) * g.resolution_m;
      const double d2 = (cx - f.centroid_x_m) * (cx - f.centroid_x_m) +
                        (cy - f.centroid_y_m) * (cy - f.centroid_y_m);
      if (d2 < best) {
        best = d2;
        goal_k = k;
      }
    }
    f.goal_x_m = g.origin_x_m + (f.cells[goal_k].ix + 0.5) * g.resolution_m;
    f.goal_y_m = g.origin_y_m + (f.cells[goal_k].iy + 0.5) * g.resolution_m;
    f.path_distance_m = dist_[members[goal_k]] / static_cast<double>(kStraight) * g.resolution_m;
    // A priori terms averaged over evenly spaced cells of the frontier.
    const std::size_t stride = (members.size() + options_.max_samples_per_frontier - 1) /
                               options_.max_samples_per_frontier;
    double mob = 0.0, vic = 0.0;
    std::size_t samples = 0;
    for (std::size_t k = 0; k < f.cells.size(); k += stride) {
      const double cx = g.origin_x_m + (f.cells[k].ix + 0.5) * g.resolution_m;
      const double cy = g.origin_y_m + (f.cells[k].iy + 0.5) * g.resolution_m;
      if (terms_.mobility_cost) mob += clamp01(terms_.mobility_cost(cx, cy));
      if (terms_.victim_value) vic += clamp01(terms_.victim_value(cx, cy));
      ++samples;
    }
    f.mobility_cost = mob / static_cast<double>(samples);
    f.victim_value = vic / static_cast<double>(samples);
    fresh.push_back(std::move(f));
  }

  assignIds(fresh, w, h);
  std::sort(fresh.begin(), fresh.end(),
            [](const Frontier& a, const Frontier& b) { return a.id < b.id; });

  const FrontierExplorerParams& p = params_;
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    Frontier& f = fresh[i];
    f.utility = p.vict_weight * f.victim_value - p.mob_weight * f.mobility_cost -
                p.dist_weight * f.path_distance_m / options_.distance_normaliser_m;
    f.blacklisted = isBlacklisted(f);
    if (f.blacklisted || !p.expl_enabled) continue;
    if (invalidator_ && invalidator_(f)) {
      f.invalidated = true;
      continue;
    }
    if (!best || f.utility > fresh[*best].utility) best = i;  // ids ascend: ties keep the lower id
  }
  out.frontiers = std::move(fresh);
  out.goal = p.expl_enabled ? best : std::nullopt;
  result_ = std::move(out);
  return result_;
}

}  // namespace ctxsar::robot
