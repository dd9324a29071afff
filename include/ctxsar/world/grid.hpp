#pragma once
/// @file
/// Grid geometry shared by every map layer: nav2's convention, cell (0, 0) is the lower-left
/// pixel of the image, x grows to the right (columns), y grows up (rows counted from the bottom).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace ctxsar::world {

/// A cell index: ix is the column, iy the row counted from the bottom (lower-left is (0, 0)).
struct Cell {
  int ix = 0;
  int iy = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// Where a grid lies in the world frame. The origin is the world pose (x, y, yaw) of the
/// lower-left corner of cell (0, 0), as in nav2's map YAML. yaw is kept but, as in nav2's
/// map_server, not applied to lookups (every nav2 consumer assumes 0).
struct GridGeometry {
  int width = 0;               ///< cells along x
  int height = 0;              ///< cells along y
  double resolution_m = 0.05;  ///< metres per cell
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;

  /// The cell that holds world point (x, y) in metres, or nullopt when it is off the grid.
  std::optional<Cell> cellAt(double x_m, double y_m) const;
  /// The world point (metres) at the centre of a cell.
  void cellCentre(Cell c, double& x_m, double& y_m) const;
  bool contains(Cell c) const { return c.ix >= 0 && c.iy >= 0 && c.ix < width && c.iy < height; }
  /// Row-major index (iy * width + ix); the caller checks contains().
  std::size_t index(Cell c) const { return static_cast<std::size_t>(c.iy) * width + c.ix; }
  friend bool operator==(const GridGeometry&, const GridGeometry&) = default;
};

/// A layer of 8-bit values on a GridGeometry, row-major from the lower-left cell.
template <typename T>
struct GridLayer {
  GridGeometry geometry;
  std::vector<T> data;  ///< geometry.width * geometry.height values
  const T& at(Cell c) const { return data[geometry.index(c)]; }
  T& at(Cell c) { return data[geometry.index(c)]; }
};

}  // namespace ctxsar::world
