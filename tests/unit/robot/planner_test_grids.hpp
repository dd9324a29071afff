#pragma once
// Synthetic occupancy grids and path checks shared by the navigator's tests (planner, follower,
// navigator). Header-only; not a test binary (the glob builds *_test.cpp only).

#include <cmath>
#include <cstdint>
#include <ctxsar/robot/path_planner.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <string>
#include <vector>

namespace ctxsar::robot::testing {

/// A width_m x height_m grid at `res` with its lower-left corner at (0, 0), every cell `fill`.
inline world::OccupancyGrid makeGrid(double width_m, double height_m, double res,
                                     std::int8_t fill = world::OccupancyGrid::kFree) {
  world::OccupancyGrid g;
  g.geometry.width = static_cast<int>(std::lround(width_m / res));
  g.geometry.height = static_cast<int>(std::lround(height_m / res));
  g.geometry.resolution_m = res;
  g.data.assign(static_cast<std::size_t>(g.geometry.width) * g.geometry.height, fill);
  return g;
}

/// Sets every cell whose centre lies in [x0, x1] x [y0, y1] (metres) to `value`.
inline void fillRect(world::OccupancyGrid& g, double x0, double y0, double x1, double y1,
                     std::int8_t value = world::OccupancyGrid::kOccupied) {
  const double res = g.geometry.resolution_m;
  for (int iy = 0; iy < g.geometry.height; ++iy)
    for (int ix = 0; ix < g.geometry.width; ++ix) {
      const double x = (ix + 0.5) * res, y = (iy + 0.5) * res;
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) g.at({ix, iy}) = value;
    }
}

/// Walls of one cell around the border.
inline void addBorder(world::OccupancyGrid& g) {
  const double w = g.geometry.width * g.geometry.resolution_m,
               h = g.geometry.height * g.geometry.resolution_m;
  const double c = g.geometry.resolution_m;
  fillRect(g, 0, 0, w, c);
  fillRect(g, 0, h - c, w, h);
  fillRect(g, 0, 0, c, h);
  fillRect(g, w - c, 0, w, h);
}

/// The value of the cell holding (x, y); kOccupied off the grid.
inline int cellValueAt(const world::OccupancyGrid& g, double x, double y) {
  const double res = g.geometry.resolution_m;
  const int ix = static_cast<int>(std::floor((x - g.geometry.origin_x_m) / res));
  const int iy = static_cast<int>(std::floor((y - g.geometry.origin_y_m) / res));
  if (ix < 0 || iy < 0 || ix >= g.geometry.width || iy >= g.geometry.height)
    return world::OccupancyGrid::kOccupied;
  return g.at({ix, iy});
}

/// Walks every segment of `path` at a tenth of a cell and returns a description of the first
/// point that lies in an occupied cell (or off the grid), "" when there is none.
inline std::string firstCrossing(const world::OccupancyGrid& g, const std::vector<Waypoint>& path) {
  const double step = g.geometry.resolution_m / 10.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Waypoint a = path[i], b = path[i + 1];
    const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double x = a.x_m + t * (b.x_m - a.x_m), y = a.y_m + t * (b.y_m - a.y_m);
      if (cellValueAt(g, x, y) == world::OccupancyGrid::kOccupied)
        return "segment " + std::to_string(i) + " crosses an occupied cell at (" +
               std::to_string(x) + ", " + std::to_string(y) + ")";
    }
  }
  return "";
}

/// Smallest distance from any point of `path` (sampled at a tenth of a cell) to the centre of an
/// occupied cell, minus half a cell: a brute-force check independent of ClearanceField.
inline double bruteForceClearance(const world::OccupancyGrid& g,
                                  const std::vector<Waypoint>& path) {
  const double res = g.geometry.resolution_m;
  std::vector<std::pair<double, double>> obstacles;
  for (int iy = 0; iy < g.geometry.height; ++iy)
    for (int ix = 0; ix < g.geometry.width; ++ix)
      if (g.at({ix, iy}) == world::OccupancyGrid::kOccupied)
        obstacles.emplace_back((ix + 0.5) * res, (iy + 0.5) * res);
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Waypoint a = path[i], b = path[i + 1];
    const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const int n = std::max(1, static_cast<int>(std::ceil(length / (res / 10.0))));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double x = a.x_m + t * (b.x_m - a.x_m), y = a.y_m + t * (b.y_m - a.y_m);
      for (const auto& [ox, oy] : obstacles)
        best = std::min(best, std::hypot(x - ox, y - oy) - res / 2);
    }
  }
  return best;
}

}  // namespace ctxsar::robot::testing
