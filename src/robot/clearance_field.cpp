#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/clearance_field.hpp>
#include <limits>
#include <string>

namespace ctxsar::robot {
namespace {

constexpr double kInf = 1e20;  // "no obstacle" in squared cell units; far above any grid size²

/// 1-D squared Euclidean distance transform of f (Felzenszwalb & Huttenlocher, "Distance
/// Transforms of Sampled Functions", 2012): d[q] = min_p (q - p)² + f[p]. Scratch vectors are
/// passed in to avoid per-line allocation.
void distanceTransform1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                         std::vector<double>& z) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(f.size());
  auto intersection = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
           (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s = intersection(q, v[k]);
    while (s <= z[k]) {  // z[0] = -inf stops the loop at k = 0
      --k;
      s = intersection(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

ClearanceField::ClearanceField(const world::OccupancyGrid& map,
                               const ClearanceFieldOptions& options,
                               const CriticalQuery& is_critical)
    : geometry_(map.geometry) {
  const auto& g = map.geometry;
  if (g.width <= 0 || g.height <= 0)
    throw LogicError("ClearanceField: empty grid (" + std::to_string(g.width) + " x " +
                     std::to_string(g.height) + " cells)");
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m))
    throw LogicError("ClearanceField: grid resolution must be positive and finite, got " +
                     std::to_string(g.resolution_m));
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  if (map.data.size() != n)
    throw LogicError("ClearanceField: grid holds " + std::to_string(map.data.size()) +
                     " values, expected " + std::to_string(n) + " (width * height)");
  if (options.occupied_threshold < 1 || options.occupied_threshold > 100)
    throw LogicError("ClearanceFieldOptions.occupied_threshold must be in [1, 100], got " +
                     std::to_string(options.occupied_threshold));

  inv_resolution_ = 1.0 / g.resolution_m;
  width_ = g.width;
  height_ = g.height;
  const int w = g.width, h = g.height;
  std::vector<double> sq(n);
  bool any_obstacle = false;
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
      const int value = map.data[i];
      bool obstacle = value < 0 ? !options.unknown_is_free : value >= options.occupied_threshold;
      if (!obstacle && is_critical) {
        const double x = g.origin_x_m + (ix + 0.5) * g.resolution_m;
        const double y = g.origin_y_m + (iy + 0.5) * g.resolution_m;
        obstacle = is_critical(x, y);
      }
      sq[i] = obstacle ? 0.0 : kInf;
      any_obstacle = any_obstacle || obstacle;
    }
  }
  clearance_m_.assign(n, std::numeric_limits<float>::infinity());
  if (!any_obstacle) return;

  // Columns, then rows (the transform is separable). The columns' input is 0 or kInf, so
  // their transform is the squared distance to the column's nearest obstacle cell, found by a
  // scan down and a scan up, row by row (contiguous, unlike a column's stride): the same
  // integers the general transform gives, and kInf where a column has no obstacle (there the
  // general one gave kInf plus a little, which the row pass never picks: any_obstacle means
  // every row holds a finite value).
  std::vector<int> nearest(static_cast<std::size_t>(w), -1);  // per column, -1: none yet
  for (int iy = 0; iy < h; ++iy) {
    double* row = sq.data() + static_cast<std::size_t>(iy) * w;
    for (int ix = 0; ix < w; ++ix) {
      if (row[ix] == 0.0) nearest[ix] = iy;
      const double gap = nearest[ix] < 0 ? 0.0 : static_cast<double>(iy - nearest[ix]);
      row[ix] = nearest[ix] < 0 ? kInf : gap * gap;
    }
  }
  std::fill(nearest.begin(), nearest.end(), -1);
  for (int iy = h - 1; iy >= 0; --iy) {
    double* row = sq.data() + static_cast<std::size_t>(iy) * w;
    for (int ix = 0; ix < w; ++ix) {
      if (row[ix] == 0.0) nearest[ix] = iy;
      if (nearest[ix] < 0) continue;
      const double gap = static_cast<double>(nearest[ix] - iy);
      row[ix] = std::min(row[ix], gap * gap);
    }
  }
  const int longest = std::max(w, h);
  std::vector<double> f(longest), d(longest), z(longest + 1);
  std::vector<int> v(longest);
  f.resize(w);
  d.resize(w);
  for (int iy = 0; iy < h; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * w;
    for (int ix = 0; ix < w; ++ix) f[ix] = sq[row + ix];
    distanceTransform1d(f, d, v, z);
    for (int ix = 0; ix < w; ++ix) sq[row + ix] = d[ix];
  }
  const double res = g.resolution_m;
  for (std::size_t i = 0; i < n; ++i) {
    const double cells = std::sqrt(sq[i]);
    clearance_m_[i] = cells == 0.0 ? 0.0f : static_cast<float>(std::max(0.0, (cells - 0.5) * res));
  }
}

bool ClearanceField::contains(double x_m, double y_m) const { return indexAt(x_m, y_m) >= 0; }

bool ClearanceField::isObstacleAt(double x_m, double y_m) const {
  const long i = indexAt(x_m, y_m);
  return i >= 0 && clearance_m_[static_cast<std::size_t>(i)] == 0.0f;
}

}  // namespace ctxsar::robot
