#include <cmath>
#include <ctxsar/world/grid.hpp>

namespace ctxsar::world {

std::optional<Cell> GridGeometry::cellAt(double x_m, double y_m) const {
  if (!(resolution_m > 0.0)) return std::nullopt;
  const double fx = std::floor((x_m - origin_x_m) / resolution_m);
  const double fy = std::floor((y_m - origin_y_m) / resolution_m);
  // Also rejects NaN (every comparison with NaN is false).
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return std::nullopt;
  return Cell{static_cast<int>(fx), static_cast<int>(fy)};
}

void GridGeometry::cellCentre(Cell c, double& x_m, double& y_m) const {
  x_m = origin_x_m + (c.ix + 0.5) * resolution_m;
  y_m = origin_y_m + (c.iy + 0.5) * resolution_m;
}

}  // namespace ctxsar::world
