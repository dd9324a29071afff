#pragma once
/// @file
/// The exploration S module: wavefront frontier detection (WFD) on the robot's occupancy grid,
/// clustering into frontiers with ids stable across cycles, and the choice of the best
/// frontier by a utility weighted by Table 2's mob_weight, vict_weight and dist_weight
/// (docs/mapping.md §3 gives the formula).

#include <array>
#include <cstddef>
#include <cstdint>
#include <ctxsar/world/apriori_map.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <functional>
#include <optional>
#include <vector>

namespace ctxsar::robot {

using FrontierId = std::uint32_t;

/// One frontier: a connected set of known-free cells next to unknown space, reachable from
/// the robot through known-free cells.
struct Frontier {
  FrontierId id = 0;          ///< stable across cycles while the frontier persists (never 0)
  double centroid_x_m = 0.0;  ///< mean of the cells' centres, world frame
  double centroid_y_m = 0.0;
  double goal_x_m = 0.0;  ///< the frontier cell nearest the centroid: where to drive
  double goal_y_m = 0.0;
  std::size_t size_cells = 0;
  double path_distance_m = 0.0;  ///< wavefront (octile) path length from the robot to the goal
  double mobility_cost = 0.0;    ///< mean a priori mobility cost of the cells, [0, 1]
  double victim_value = 0.0;     ///< mean a priori victim value of the cells, [0, 1]
  double utility = 0.0;          ///< see FrontierExplorer; higher is better
  bool blacklisted = false;      ///< within a blacklisted disc: never chosen, not asked
  bool invalidated = false;      ///< the invalidate_frontier callback said true: never chosen
  std::vector<world::Cell> cells;
};

/// Construction-time options; docs/mapping.md gives the rationale of every default.
struct FrontierExplorerOptions {
  double min_frontier_length_m =
      0.6;  ///< clusters with fewer cells than this / resolution are dropped
  double distance_normaliser_m = 20.0;  ///< d in the utility is path_distance_m / this
  double id_match_radius_m = 2.0;       ///< a new cluster inherits the id of an old one this close
  double default_blacklist_radius_m = 1.0;
  std::size_t max_samples_per_frontier =
      64;  ///< a priori terms are averaged over at most this many cells
  /// The wavefront avoids free cells whose centre is closer than this to an occupied cell's
  /// near face (gaps the robot cannot pass), except within min_clearance_m + one cell of the
  /// robot's start, so a robot next to a wall can still leave it. 0 disables the check.
  double min_clearance_m = 0.2;
};

/// Table 2's exploration parameters as numbers (the context layer's Tc/d maps the atoms).
struct FrontierExplorerParams {
  bool expl_enabled = true;  ///< false: frontiers are still detected, but no goal is chosen
  double mob_weight = 1.0;   ///< w_m >= 0
  double vict_weight = 0.5;  ///< w_v >= 0
  double dist_weight = 1.0;  ///< w_d >= 0
};

/// Where the a priori knowledge comes from; either may be empty (the term is then 0).
/// Both take a world point in metres and must return a value in [0, 1] (clamped otherwise).
struct FrontierTerms {
  std::function<double(double x_m, double y_m)> mobility_cost;  ///< 0 easy … 1 hard
  std::function<double(double x_m, double y_m)> victim_value;   ///< 0 worthless … 1 best
};

/// `invalidate_frontier`, asked once per candidate frontier per cycle (true: discard it). It
/// runs synchronously on the thread that calls FrontierExplorer::update (the S loop's), so it
/// must be quick and must not wait for the context loop: e.g. answer from the last context
/// cycle's per-frontier decisions, or from a query that is cheap on that thread.
using FrontierInvalidator = std::function<bool(const Frontier&)>;

/// The recommended a priori terms (docs/mapping.md §3): mobility cost Easy 0, Medium 0.5,
/// Hard 1, Unknown 0.5; victim value = ease of detecting victims there: Easy 1, Medium 0.5,
/// Hard 0, Unknown 0.5.
inline double mobilityCostOf(world::Mobility m) {
  switch (m) {
    case world::Mobility::Easy:
      return 0.0;
    case world::Mobility::Medium:
      return 0.5;
    case world::Mobility::Hard:
      return 1.0;
    case world::Mobility::Unknown:
      break;
  }
  return 0.5;
}
inline double victimValueOf(world::VictimDifficulty v) {
  switch (v) {
    case world::VictimDifficulty::Easy:
      return 1.0;
    case world::VictimDifficulty::Medium:
      return 0.5;
    case world::VictimDifficulty::Hard:
      return 0.0;
    case world::VictimDifficulty::Unknown:
      break;
  }
  return 0.5;
}

/// mobilityCostOf / victimValueOf read from an a priori map. The map is borrowed: it must
/// outlive every explorer the terms are given to (AprioriMap's const lookups are thread-safe).
FrontierTerms aprioriTerms(const world::AprioriMap& map);

/// What one cycle found.
struct ExplorationResult {
  std::vector<Frontier> frontiers;  ///< sorted by id
  std::optional<std::size_t> goal;  ///< index into frontiers of the chosen one, if any
  std::size_t cells_visited = 0;    ///< free cells the wavefront reached
  std::size_t frontier_cells = 0;   ///< frontier cells before clustering and the size filter
};

/// Utility of frontier f (higher is better):
///   U(f) = w_v · victim_value(f) − w_m · mobility_cost(f) − w_d · path_distance_m(f) /
///   distance_normaliser_m
/// The chosen frontier maximises U among those neither blacklisted nor invalidated; ties go to
/// the lower id. Not thread-safe: owned and called by the S loop's thread (the invalidator is
/// called on that thread, synchronously).
class FrontierExplorer {
 public:
  /// Throws ctxsar::LogicError naming the field when an option is non-finite or out of range.
  explicit FrontierExplorer(FrontierExplorerOptions options = {}, FrontierTerms terms = {});

  /// Throws ctxsar::LogicError when a weight is negative or not finite.
  void setParams(const FrontierExplorerParams& params);
  const FrontierExplorerParams& params() const { return params_; }
  void setInvalidator(FrontierInvalidator invalidator) { invalidator_ = std::move(invalidator); }
  void setTerms(FrontierTerms terms) { terms_ = std::move(terms); }

  /// One cycle on `map` (100 occupied, 0 free, -1 unknown; other values > 50 count as
  /// occupied, 1..50 as free) from the robot at (x, y), world frame. The wavefront starts at
  /// the robot's cell whatever its value. A robot off the grid finds no frontier. Throws
  /// ctxsar::LogicError when the map's data size disagrees with its geometry or it has more
  /// than 3e8 cells.
  ///
  /// `known_bound`, when given, is a box outside which every cell of `map` is unknown (e.g.
  /// OccupancyMapper::exploredBox()): the update then works in it instead of scanning the whole
  /// grid for the known cells, with the same result. A wrong bound loses the frontiers outside it.
  const ExplorationResult& update(const world::OccupancyGrid& map, double robot_x_m,
                                  double robot_y_m, const world::CellBox* known_bound = nullptr);

  /// The last update()'s result.
  const ExplorationResult& result() const { return result_; }
  /// The last chosen frontier, if any.
  const Frontier* goal() const;

  /// Frontiers whose goal or centroid lies within radius_m of (x, y) are never chosen again
  /// (the navigator could not reach them). radius <= 0 uses default_blacklist_radius_m.
  void blacklist(double x_m, double y_m, double radius_m = 0.0);
  /// Blacklists around the goal of frontier `id` of the last cycle; false if no such frontier.
  bool blacklist(FrontierId id, double radius_m = 0.0);
  void clearBlacklist() { blacklist_.clear(); }

 private:
  struct Disc {
    double x_m, y_m, radius_m;
  };
  bool isBlacklisted(const Frontier& f) const;
  void assignIds(std::vector<Frontier>& fresh, int w, int h);  // w x h: the grid

  FrontierExplorerOptions options_;
  FrontierTerms terms_;
  FrontierExplorerParams params_;
  FrontierInvalidator invalidator_;
  std::vector<Disc> blacklist_;
  ExplorationResult result_;
  FrontierId next_id_ = 1;
  // Scratch reused every cycle, over the window of the known cells (see update()): cell class
  // and marks, wavefront distance, Dial's bucket queue (15 = diagonal cost + 1), the frontier
  // cells in wavefront order, the clustering's stack and members.
  std::vector<std::uint8_t> cls_, occ_;
  std::vector<std::uint32_t> dist_;
  std::array<std::vector<std::uint32_t>, 15> buckets_;
  std::vector<std::uint32_t> frontier_cells_, stack_, members_;
  std::vector<std::uint32_t> owner_;  // assignIds: grid-sized, zero between calls
};

}  // namespace ctxsar::robot
