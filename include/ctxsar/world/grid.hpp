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

/// An inclusive box of cells, [min_ix, max_ix] x [min_iy, max_iy]; empty when max < min.
struct CellBox {
  int min_ix = 0, min_iy = 0, max_ix = -1, max_iy = -1;
  bool empty() const { return max_ix < min_ix || max_iy < min_iy; }
  /// Grows the box to hold (ix, iy).
  void add(int ix, int iy) {
    if (empty()) {
      min_ix = max_ix = ix;
      min_iy = max_iy = iy;
      return;
    }
    if (ix < min_ix) min_ix = ix;
    if (ix > max_ix) max_ix = ix;
    if (iy < min_iy) min_iy = iy;
    if (iy > max_iy) max_iy = iy;
  }
  friend bool operator==(const CellBox&, const CellBox&) = default;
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
