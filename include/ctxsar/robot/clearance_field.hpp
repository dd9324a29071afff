#pragma once
/// @file
/// Obstacle clearance on an occupancy grid: an exact Euclidean distance transform
/// (Felzenszwalb & Huttenlocher 2012) of the obstacle cells, queried in O(1). It is what the
/// planners' validity checkers and the fine planner's clearance objective read.

#include <cmath>
#include <ctxsar/robot/path_planner.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <vector>

namespace ctxsar::robot {

/// Which cells of the grid count as obstacles.
struct ClearanceFieldOptions {
  /// Unknown cells (-1) are free (true: exploration plans into the unknown, towards frontiers)
  /// or obstacles (false).
  bool unknown_is_free = true;
  /// A cell whose value is >= this is an obstacle (nav2: 100 is lethal; scale-mode maps give
  /// 0..100). Must be in [1, 100].
  int occupied_threshold = 65;
};

/// Immutable after construction; all member functions are const and thread-safe. Copies the
/// data it needs (does not keep a reference to the grid).
///
/// Clearance of a world point p (metres): let c be the cell that holds p and d the distance
/// between c's centre and the centre of the nearest obstacle cell; clearance = max(0, d - res/2),
/// i.e. the distance from c's centre to the near face of the nearest obstacle cell (exact along
/// the axes, within res/2 of the true distance otherwise). Obstacle cells and points off the grid
/// have clearance 0. A grid without obstacles has infinite clearance everywhere on it.
class ClearanceField {
 public:
  /// Throws ctxsar::LogicError on an empty grid, a data size that does not match the geometry,
  /// a non-positive resolution or an occupied_threshold outside [1, 100]. `is_critical` (may be
  /// empty) is called once per cell centre; a critical cell is an obstacle.
  ClearanceField(const world::OccupancyGrid& map, const ClearanceFieldOptions& options,
                 const CriticalQuery& is_critical = {});

  /// Clearance at world point (x, y), metres; see the class comment.
  double clearanceAt(double x_m, double y_m) const {
    const long i = indexAt(x_m, y_m);
    return i < 0 ? 0.0 : static_cast<double>(clearance_m_[static_cast<std::size_t>(i)]);
  }
  /// True when (x, y) lies on the grid.
  bool contains(double x_m, double y_m) const;
  /// True when the cell holding (x, y) is an obstacle (false off the grid).
  bool isObstacleAt(double x_m, double y_m) const;
  const world::GridGeometry& geometry() const { return geometry_; }

 private:
  /// Row-major cell index, or -1 off the grid (NaN included: every comparison with NaN fails).
  /// Multiplies by the inverse resolution (this is the planners' innermost call).
  long indexAt(double x_m, double y_m) const {
    const double fx = (x_m - geometry_.origin_x_m) * inv_resolution_;
    const double fy = (y_m - geometry_.origin_y_m) * inv_resolution_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return -1;
    return static_cast<long>(fy) * geometry_.width + static_cast<long>(fx);
  }

  world::GridGeometry geometry_;
  double inv_resolution_ = 1.0;
  double width_ = 0.0, height_ = 0.0;  ///< the geometry's, as doubles
  std::vector<float> clearance_m_;  ///< per cell; +inf when there is no obstacle at all
};

}  // namespace ctxsar::robot
