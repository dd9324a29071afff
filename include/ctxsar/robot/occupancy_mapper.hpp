#pragma once
/// @file
/// The robot's 2-D occupancy mapper (the paper's "mapper" S module, horizontal laser): a
/// log-odds grid updated by Bresenham ray casting, published as a nav2-style OccupancyGrid
/// (100 occupied, 0 free, -1 unknown) for the planner and the frontier explorer.

#include <cstdint>
#include <ctxsar/robot/laser_scan.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <vector>

namespace ctxsar::robot {

/// Construction-time options; docs/mapping.md gives the rationale of every default.
/// Log-odds are natural logarithms of p / (1 - p).
struct OccupancyMapperOptions {
  double resolution_m = 0.1;    ///< cell size
  double size_x_m = 250.0;      ///< extent along x (rounded up to whole cells)
  double size_y_m = 250.0;      ///< extent along y
  double origin_x_m = 0.0;      ///< world x of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;      ///< world y of the lower-left corner of cell (0, 0)
  double log_odds_hit = 0.85;   ///< added to the cell a beam ends in (p_hit = 0.70)
  double log_odds_miss = -0.4;  ///< added to each cell a beam crosses (p_miss = 0.40)
  double log_odds_min =
      -2.0;  ///< clamping floor (p = 0.12): a free cell turns occupied after 4 hits
  double log_odds_max =
      3.5;  ///< clamping ceiling (p = 0.97): an occupied cell stops being one after 8 misses
  double occupied_above_log_odds = 0.6;  ///< > this → 100 (p > 0.65, nav2's occupied_thresh)
  double free_below_log_odds = -0.2;     ///< < this → 0 (p < 0.45: one miss marks a cell free)
  /// A beam with no return clears cells up to min(range_max_m, this) (0 disables clearing).
  double no_return_clear_range_m = 10.0;
};

/// The map layers' own switches (Table 2, module "mapper"), set by the context layer each cycle.
struct OccupancyMapperParams {
  bool map_enabled = true;  ///< false: scans are not integrated (the map is frozen)
};

/// The cells whose published value (100 / 0 / -1) changed since the last takeChanges(), each
/// listed once, with their bounding box (the CellBox part, inclusive; empty with `cells`).
struct MapChanges : world::CellBox {
  std::vector<world::Cell> cells;
  bool empty() const { return cells.empty(); }
};

/// Owned and called by the S loop's thread; const member functions may be called concurrently
/// with each other but not with integrate().
class OccupancyMapper {
 public:
  /// Throws ctxsar::LogicError naming the field when an option is non-finite or out of range
  /// (resolution <= 0, sizes <= 0 or above 100 000 cells a side or 4e8 in all, hit <= 0, miss >= 0,
  /// min >= 0 >= max ordering violated, thresholds outside [min, max] or free >= occupied).
  explicit OccupancyMapper(OccupancyMapperOptions options = {});

  void setParams(const OccupancyMapperParams& params) { params_ = params; }
  const OccupancyMapperParams& params() const { return params_; }

  /// Integrates one scan taken at `robot_pose` (world frame). Returns false, changing nothing,
  /// when map_enabled is false; throws ctxsar::InputError when the scan fails LaserScan::valid()
  /// or the pose is not finite. Beams leaving the grid are clipped at its border. Each cell is
  /// updated at most once per scan, a hit winning over a miss (as OctoMap's insertPointCloud).
  bool integrate(const LaserScan& scan, const Pose2D& robot_pose);

  /// The published grid; stays valid (and is updated in place) for the mapper's lifetime.
  const world::OccupancyGrid& grid() const { return grid_; }
  const world::GridGeometry& geometry() const { return grid_.geometry; }
  /// Log-odds of a cell (0 = never observed); the caller checks geometry().contains(c).
  double logOdds(world::Cell c) const;
  /// Number of cells currently published as free or occupied.
  std::size_t knownCellCount() const { return known_cells_; }
  /// knownCellCount() times the cell area, m². Can shrink: a cell whose evidence cancels out
  /// is published unknown again.
  double knownAreaM2() const;
  /// Cells that have been published free or occupied at least once since the last clear():
  /// what the laser has observed while mapping was enabled. Never decreases.
  std::size_t exploredCellCount() const { return explored_cells_; }
  /// exploredCellCount() times the cell area: the paper's "explored area" (Table 5), m².
  double exploredAreaM2() const;
  /// The bounding box of the explored cells: every cell outside it is unknown (a cell inside
  /// may be unknown again). Empty before the first observation; never shrinks until clear().
  const world::CellBox& exploredBox() const { return explored_box_; }
  /// Returns the cells that changed since the previous call and forgets them.
  MapChanges takeChanges();
  /// Forgets the occupied cells whose centre lies within radius_m of (x_m, y_m) (world frame):
  /// their log-odds return to 0, so they read unknown until the laser sees them again (the
  /// navigator's failure recovery: obstacles that walled the robot in may have been transient
  /// or noise). Explored area is unchanged (it never shrinks). Free cells are kept.
  void clearAround(double x_m, double y_m, double radius_m);
  /// Forgets everything: all cells unknown, no pending changes.
  void clear();

 private:
  void update(std::size_t index, std::int16_t delta);

  OccupancyMapperOptions options_;
  OccupancyMapperParams params_;
  world::OccupancyGrid grid_;
  std::vector<std::int16_t> log_odds_;  // fixed point, kScale units per log-odds unit
  std::int16_t hit_, miss_, min_, max_, occupied_above_, free_below_;
  std::vector<std::uint8_t> scan_mark_;      // per-cell marks of the scan being integrated
  std::vector<std::uint32_t> scan_touched_;  // cells marked in scan_mark_
  std::vector<bool> changed_flag_;
  MapChanges changes_;
  std::size_t known_cells_ = 0;
  std::vector<std::uint8_t> explored_;  // per cell: ever published known
  std::size_t explored_cells_ = 0;
  world::CellBox explored_box_;
};

}  // namespace ctxsar::robot
