#include <algorithm>
#include <array>
#include <cmath>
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
constexpr std::uint32_t kInf = std::numeric_limits<std::uint32_t>::max();

constexpr std::uint8_t kFrontierBit = 1;
constexpr std::uint8_t kClusteredBit = 2;
constexpr std::uint8_t kTightBit = 4;  // free but closer than min_clearance_m to an obstacle

bool isUnknown(std::int8_t v) { return v < 0; }
bool isFree(std::int8_t v) { return v >= 0 && v <= 50; }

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

void FrontierExplorer::assignIds(std::vector<Frontier>& fresh) {
  const std::vector<Frontier>& old = result_.frontiers;
  std::vector<FrontierId> assigned(fresh.size(), 0);
  std::vector<bool> old_taken(old.size(), false);

  // 1. Shared cells: a frontier the robot has not looked at keeps most of its cells.
  std::vector<std::tuple<int, int, std::uint32_t>> cell_owner;  // (ix, iy, old index)
  for (std::size_t k = 0; k < old.size(); ++k)
    for (const world::Cell& c : old[k].cells)
      cell_owner.emplace_back(c.ix, c.iy, static_cast<std::uint32_t>(k));
  std::sort(cell_owner.begin(), cell_owner.end());
  std::vector<std::tuple<std::size_t, std::size_t, std::size_t>>
      votes;  // (-count via sort, fresh, old)
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    std::vector<std::size_t> count(old.size(), 0);
    for (const world::Cell& c : fresh[i].cells) {
      const auto it =
          std::lower_bound(cell_owner.begin(), cell_owner.end(), std::make_tuple(c.ix, c.iy, 0u));
      if (it != cell_owner.end() && std::get<0>(*it) == c.ix && std::get<1>(*it) == c.iy)
        ++count[std::get<2>(*it)];
    }
    for (std::size_t k = 0; k < old.size(); ++k)
      if (count[k] > 0) votes.emplace_back(count[k], i, k);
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
                                                  double robot_y_m) {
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

  // Scratch: reset only what the previous cycle touched.
  if (dist_.size() != n) {
    dist_.assign(n, kInf);
    mark_.assign(n, 0);
    touched_.clear();
  } else {
    for (const std::uint32_t i : touched_) {
      dist_[i] = kInf;
      mark_[i] = 0;
    }
    touched_.clear();
  }

  const double fx = std::floor((robot_x_m - g.origin_x_m) / g.resolution_m);
  const double fy = std::floor((robot_y_m - g.origin_y_m) / g.resolution_m);
  const bool on_grid =
      std::isfinite(fx) && std::isfinite(fy) && fx >= 0 && fy >= 0 && fx < g.width && fy < g.height;

  std::vector<std::uint32_t> frontier_cells;  // in wavefront order: deterministic
  if (on_grid) {
    const int w = g.width, h = g.height;
    const auto start =
        static_cast<std::uint32_t>(static_cast<std::size_t>(fy) * w + static_cast<std::size_t>(fx));
    const std::int8_t* v = map.data.data();
    // Clearance: mark the free cells within reach of an occupied cell (centre to centre,
    // min_clearance_m + half a cell, in cells) as tight, by stamping a disc around each
    // occupied cell.
    const double reach = (options_.min_clearance_m + 0.5 * g.resolution_m) / g.resolution_m;
    std::vector<std::pair<int, int>> disc;
    if (options_.min_clearance_m > 0.0) {
      const int rc = static_cast<int>(std::ceil(reach));
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx)
          if ((dx != 0 || dy != 0) && dx * dx + dy * dy < reach * reach) disc.emplace_back(dx, dy);
    }
    if (!disc.empty()) {
      for (std::size_t i = 0; i < n; ++i) {
        if (isFree(v[i]) || isUnknown(v[i])) continue;
        const int ox = static_cast<int>(i % w), oy = static_cast<int>(i / w);
        for (const auto& [dx, dy] : disc) {
          const int x = ox + dx, y = oy + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          const std::size_t j = static_cast<std::size_t>(y) * w + x;
          if ((mark_[j] & kTightBit) || !isFree(v[j])) continue;
          mark_[j] |= kTightBit;
          touched_.push_back(static_cast<std::uint32_t>(j));
        }
      }
    }
    // Tight cells stay passable while the wave is within this of the start (tenths of a cell).
    const auto escape = static_cast<std::uint32_t>(std::ceil((reach + 1.0) * kStraight));
    std::array<std::vector<std::uint32_t>, kBuckets> buckets;
    dist_[start] = 0;
    touched_.push_back(start);
    buckets[0].push_back(start);
    std::size_t pending = 1;
    for (std::uint32_t d = 0; pending > 0; ++d) {
      auto& bucket = buckets[d % kBuckets];
      // Relaxing from distance d only pushes to d + 10 or d + 14, never into this bucket.
      for (std::size_t b = 0; b < bucket.size(); ++b) {
        const std::uint32_t u = bucket[b];
        --pending;
        if (dist_[u] != d) continue;  // stale entry
        ++out.cells_visited;
        const int ux = static_cast<int>(u % w), uy = static_cast<int>(u / w);
        const bool left = ux > 0, right = ux + 1 < w, down = uy > 0, up = uy + 1 < h;
        if (u != start || isFree(v[u])) {
          if ((left && isUnknown(v[u - 1])) || (right && isUnknown(v[u + 1])) ||
              (down && isUnknown(v[u - w])) || (up && isUnknown(v[u + w]))) {
            mark_[u] |= kFrontierBit;
            frontier_cells.push_back(u);
          }
        }
        const bool escaping = d < escape;
        auto pass = [&](std::uint32_t c) {
          return isFree(v[c]) && (escaping || !(mark_[c] & kTightBit));
        };
        auto relax = [&](std::uint32_t nb, std::uint32_t cost) {
          if (!pass(nb)) return;
          const std::uint32_t nd = d + cost;
          if (nd >= dist_[nb]) return;
          if (dist_[nb] == kInf) touched_.push_back(nb);
          dist_[nb] = nd;
          buckets[nd % kBuckets].push_back(nb);
          ++pending;
        };
        const bool fl = left && pass(u - 1), fr = right && pass(u + 1);
        const bool fd = down && pass(u - w), fu = up && pass(u + w);
        if (fl) relax(u - 1, kStraight);
        if (fr) relax(u + 1, kStraight);
        if (fd) relax(u - w, kStraight);
        if (fu) relax(u + w, kStraight);
        // Diagonals only between two free orthogonal cells: a Bresenham-drawn diagonal wall
        // is 8-connected, and cutting its corners would leak the wavefront through it.
        if (fl && fd) relax(u - w - 1, kDiagonal);
        if (fr && fd) relax(u - w + 1, kDiagonal);
        if (fl && fu) relax(u + w - 1, kDiagonal);
        if (fr && fu) relax(u + w + 1, kDiagonal);
      }
      bucket.clear();
    }
  }
  out.frontier_cells = frontier_cells.size();

  // Clustering: 8-connected components of frontier cells, seeded in wavefront order.
  const std::size_t min_cells = static_cast<std::size_t>(
      std::max(1.0, std::ceil(options_.min_frontier_length_m / g.resolution_m - 1e-9)));
  std::vector<Frontier> fresh;
  std::vector<std::uint32_t> stack, members;
  const int w = g.width, h = g.height;
  for (const std::uint32_t seed : frontier_cells) {
    if (mark_[seed] & kClusteredBit) continue;
    members.clear();
    stack.assign(1, seed);
    mark_[seed] |= kClusteredBit;
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      members.push_back(u);
      const int ux = static_cast<int>(u % w), uy = static_cast<int>(u / w);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = ux + dx, ny = uy + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::uint32_t nb =
              static_cast<std::uint32_t>(ny) * w + static_cast<std::uint32_t>(nx);
          if ((mark_[nb] & kFrontierBit) && !(mark_[nb] & kClusteredBit)) {
            mark_[nb] |= kClusteredBit;
            stack.push_back(nb);
          }
        }
      }
    }
    if (members.size() < min_cells) continue;
    std::sort(members.begin(), members.end());  // row-major: independent of the fill order
    Frontier f;
    f.size_cells = members.size();
    f.cells.reserve(members.size());
    double sx = 0.0, sy = 0.0;
    for (const std::uint32_t u : members) {
      const world::Cell c{static_cast<int>(u % w), static_cast<int>(u / w)};
      f.cells.push_back(c);
      sx += g.origin_x_m + (c.ix + 0.5) * g.resolution_m;
      sy += g.origin_y_m + (c.iy + 0.5) * g.resolution_m;
    }
    f.centroid_x_m = sx / static_cast<double>(members.size());
    f.centroid_y_m = sy / static_cast<double>(members.size());
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t goal_cell = members.front();
    for (const std::uint32_t u : members) {
      const double cx = g.origin_x_m + (static_cast<int>(u % w) + 0.5) * g.resolution_m;
      const double cy = g.origin_y_m + (static_cast<int>(u / w) + 0.5) * g.resolution_m;
      const double d2 = (cx - f.centroid_x_m) * (cx - f.centroid_x_m) +
                        (cy - f.centroid_y_m) * (cy - f.centroid_y_m);
      if (d2 < best) {
        best = d2;
        goal_cell = u;
      }
    }
    f.goal_x_m = g.origin_x_m + (static_cast<int>(goal_cell % w) + 0.5) * g.resolution_m;
    f.goal_y_m = g.origin_y_m + (static_cast<int>(goal_cell / w) + 0.5) * g.resolution_m;
    f.path_distance_m = dist_[goal_cell] / static_cast<double>(kStraight) * g.resolution_m;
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

  assignIds(fresh);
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
