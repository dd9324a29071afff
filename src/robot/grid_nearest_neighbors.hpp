#pragma once
/// \file
/// An exact nearest-neighbour structure for OMPL planners in the plane: points bucketed in square
/// cells, queries searched ring by ring outwards from the query's cell. Private to src/robot.

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace ctxsar::robot {

/// Drop-in for OMPL's default GNAT in RRT* and RRTConnect trees of 2-D states
/// (docs/performance.md, "Planning"). Answers are exact: the same neighbours, in the same order,
/// as a linear scan under Euclidean distance on the points that `configure`'s function returns,
/// ties broken by insertion order (so a run never depends on addresses). Until configure() is
/// called (or while it holds few points) every query is a linear scan.
///
/// The buckets are a dense array over the points' cells, grown as points arrive (a tree's
/// points lie in its planning box, so it stays small); a spread that would need more than
/// kMaxCells buckets makes every query a linear scan, which gives the same answers.
///
/// T is an element handle (OMPL passes Motion*); the structure stores copies of the handles,
/// owns nothing they point to. Not thread-safe.
template <typename T>
class GridNearestNeighbors final : public ompl::NearestNeighbors<T> {
 public:
  using Point = std::array<double, 2>;
  using PointFunction = std::function<Point(const T&)>;

  /// cell_m: side of a bucket (m, > 0); point: the element's planar coordinates (m). Clears.
  void configure(double cell_m, PointFunction point) {
    clear();
    cell_m_ = cell_m;
    inv_cell_ = 1.0 / cell_m;
    point_ = std::move(point);
  }

  bool reportsSortedResults() const override { return true; }

  void clear() override {
    items_.clear();
    cells_.clear();
    gx0_ = gy0_ = gnx_ = gny_ = 0;
    too_spread_ = false;
    live_ = 0;
    have_bounds_ = false;
  }

  void add(const T& data) override {
    Item item{data, {0.0, 0.0}, false};
    if (point_) item.p = point_(data);
    const auto index = static_cast<std::uint32_t>(items_.size());
    items_.push_back(item);
    ++live_;
    if (!point_) return;
    const auto [cx, cy] = cellOf(item.p);
    if (!too_spread_ && cover(cx, cy)) bucket(cx, cy).push_back(index);
    if (!have_bounds_) {
      min_cx_ = max_cx_ = cx;
      min_cy_ = max_cy_ = cy;
      have_bounds_ = true;
    } else {
      min_cx_ = std::min(min_cx_, cx);
      max_cx_ = std::max(max_cx_, cx);
      min_cy_ = std::min(min_cy_, cy);
      max_cy_ = std::max(max_cy_, cy);
    }
  }

  bool remove(const T& data) override {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      Item& item = items_[i];
      if (item.removed || !(item.data == data)) continue;
      item.removed = true;
      --live_;
      if (point_ && !too_spread_) {
        const auto [cx, cy] = cellOf(item.p);
        auto& b = bucket(cx, cy);
        b.erase(std::find(b.begin(), b.end(), static_cast<std::uint32_t>(i)));
      }
      return true;
    }
    return false;
  }

  T nearest(const T& data) const override {
    std::vector<T> nbh;
    nearestK(data, 1, nbh);
    if (nbh.empty()) throw ompl::Exception("GridNearestNeighbors: no elements");
    return nbh.front();
  }

  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0 || live_ == 0) return;
    heap_.clear();
    if (!point_ || live_ <= kLinearBelow || too_spread_) {
      linearK(data, k);
    } else {
      const Point q = point_(data);
      const auto [cx, cy] = cellOf(q);
      const double edge = edgeDistance(q, cx, cy);
      // The rings before the first one that reaches the points' cells are empty.
      for (int j = ringToBounds(cx, cy);; ++j) {
        if (j > 0 && heap_.size() == k) {
          const double lb = (j - 1) * cell_m_ + edge;
          if (lb * lb > heap_.front().first.first) break;
        }
        if (coversBounds(cx, cy, j - 1)) break;  // every point was seen
        if (squareCells(cx, cy, j) > 2 * live_) {
          heap_.clear();  // rings as large as the tree: a scan is cheaper
          linearK(data, k);
          break;
        }
        forRing(cx, cy, j, [&](std::uint32_t index) { offer(q, index, k); });
      }
    }
    std::sort_heap(heap_.begin(), heap_.end());
    nbh.reserve(heap_.size());
    for (const auto& entry : heap_) nbh.push_back(items_[entry.second].data);
  }

  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    if (live_ == 0 || !(radius >= 0.0)) return;
    std::vector<Entry> found;
    auto take = [&](std::uint32_t index, double d2) {
      if (d2 <= radius * radius) found.push_back({{d2, index}, index});
    };
    if (!point_ || live_ <= kLinearBelow || too_spread_) {
      const Point q = point_ ? point_(data) : Point{0.0, 0.0};
      for (std::uint32_t i = 0; i < items_.size(); ++i)
        if (!items_[i].removed) take(i, distance2(data, q, i));
    } else {
      const Point q = point_(data);
      const auto [cx, cy] = cellOf(q);
      const double edge = edgeDistance(q, cx, cy);
      for (int j = ringToBounds(cx, cy);; ++j) {
        if (j > 0 && (j - 1) * cell_m_ + edge > radius) break;
        if (coversBounds(cx, cy, j - 1)) break;
        forRing(cx, cy, j, [&](std::uint32_t index) { take(index, distance2(data, q, index)); });
      }
    }
    std::sort(found.begin(), found.end());
    nbh.reserve(found.size());
    for (const auto& entry : found) nbh.push_back(items_[entry.second].data);
  }

  std::size_t size() const override { return live_; }

  void list(std::vector<T>& data) const override {
    data.clear();
    data.reserve(live_);
    for (const auto& item : items_)
      if (!item.removed) data.push_back(item.data);
  }

 private:
  struct Item {
    T data;
    Point p;
    bool removed;
  };
  /// ((squared distance, insertion index), insertion index): ordered by distance, then age.
  using Entry = std::pair<std::pair<double, std::uint32_t>, std::uint32_t>;
  static constexpr std::size_t kLinearBelow = 48;
  // 2^20 buckets are 24 MB of empty vectors: a 300 m square at 0.3 m buckets.
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 20;

  std::pair<int, int> cellOf(const Point& p) const {
    return {static_cast<int>(std::floor(p[0] * inv_cell_)),
            static_cast<int>(std::floor(p[1] * inv_cell_))};
  }
  std::vector<std::uint32_t>& bucket(int cx, int cy) {
    return cells_[static_cast<std::size_t>(cy - gy0_) * static_cast<std::size_t>(gnx_) +
                  static_cast<std::size_t>(cx - gx0_)];
  }
  /// Grows the bucket array to hold cell (cx, cy), at least doubling a side that grows; false
  /// (and every query linear from now on) when that would pass kMaxCells.
  bool cover(int cx, int cy) {
    if (gnx_ > 0 && cx >= gx0_ && cx < gx0_ + gnx_ && cy >= gy0_ && cy < gy0_ + gny_) return true;
    std::int64_t x0 = cx, x1 = std::int64_t{cx} + 1, y0 = cy, y1 = std::int64_t{cy} + 1;
    if (gnx_ > 0) {
      const std::int64_t ox1 = std::int64_t{gx0_} + gnx_, oy1 = std::int64_t{gy0_} + gny_;
      if (cx < gx0_) x0 = std::min<std::int64_t>(cx, std::int64_t{gx0_} - gnx_);
      else x0 = gx0_;
      if (cx >= ox1) x1 = std::max<std::int64_t>(std::int64_t{cx} + 1, ox1 + gnx_);
      else x1 = ox1;
      if (cy < gy0_) y0 = std::min<std::int64_t>(cy, std::int64_t{gy0_} - gny_);
      else y0 = gy0_;
      if (cy >= oy1) y1 = std::max<std::int64_t>(std::int64_t{cy} + 1, oy1 + gny_);
      else y1 = oy1;
    } else {
      x0 -= 8, x1 += 8, y0 -= 8, y1 += 8;
    }
    if ((x1 - x0) * (y1 - y0) > kMaxCells || x0 < std::numeric_limits<int>::min() ||
        x1 > std::numeric_limits<int>::max() || y0 < std::numeric_limits<int>::min() ||
        y1 > std::numeric_limits<int>::max()) {
      too_spread_ = true;
      cells_.clear();
      return false;
    }
    std::vector<std::vector<std::uint32_t>> grown(static_cast<std::size_t>((x1 - x0) * (y1 - y0)));
    const int nx = static_cast<int>(x1 - x0);
    for (int y = 0; y < gny_; ++y)
      for (int x = 0; x < gnx_; ++x)
        grown[static_cast<std::size_t>(gy0_ + y - y0) * nx + static_cast<std::size_t>(gx0_ + x - x0)] =
            std::move(cells_[static_cast<std::size_t>(y) * gnx_ + x]);
    cells_ = std::move(grown);
    gx0_ = static_cast<int>(x0), gy0_ = static_cast<int>(y0);
    gnx_ = nx, gny_ = static_cast<int>(y1 - y0);
    return true;
  }
  /// Distance from q to the nearest side of its own cell (m).
  double edgeDistance(const Point& q, int cx, int cy) const {
    const double x0 = cx * cell_m_, y0 = cy * cell_m_;
    return std::max(0.0,
                    std::min({q[0] - x0, x0 + cell_m_ - q[0], q[1] - y0, y0 + cell_m_ - q[1]}));
  }
  /// Whether the square of rings 0..j around (cx, cy) holds every occupied cell.
  bool coversBounds(int cx, int cy, int j) const {
    return j >= 0 && cx - j <= min_cx_ && cx + j >= max_cx_ && cy - j <= min_cy_ &&
           cy + j >= max_cy_;
  }
  /// The first ring around (cx, cy) that reaches a cell of the points' bounds (0 inside them).
  int ringToBounds(int cx, int cy) const {
    return std::max({0, min_cx_ - cx, cx - max_cx_, min_cy_ - cy, cy - max_cy_});
  }
  /// The cells of rings 0..j around (cx, cy) within the points' bounds: what a search out to
  /// ring j reads.
  std::size_t squareCells(int cx, int cy, int j) const {
    const std::int64_t nx =
        std::int64_t{std::min(cx + j, max_cx_)} - std::max(cx - j, min_cx_) + 1;
    const std::int64_t ny =
        std::int64_t{std::min(cy + j, max_cy_)} - std::max(cy - j, min_cy_) + 1;
    return nx > 0 && ny > 0 ? static_cast<std::size_t>(nx * ny) : 0;
  }
  /// Calls f(index) for every point in the cells at Chebyshev distance exactly j from (cx, cy),
  /// reading only the ring's cells within the points' bounds (the order of the calls does not
  /// matter: every answer is ordered by (distance, insertion index)).
  template <typename F>
  void forRing(int cx, int cy, int j, F&& f) const {
    auto visit = [&](int x, int y) {  // (x, y) within the bounds, hence inside cells_
      const auto& b = cells_[static_cast<std::size_t>(y - gy0_) * static_cast<std::size_t>(gnx_) +
                             static_cast<std::size_t>(x - gx0_)];
      for (const std::uint32_t index : b) f(index);
    };
    const auto in_x = [&](int x) { return x >= min_cx_ && x <= max_cx_; };
    const auto in_y = [&](int y) { return y >= min_cy_ && y <= max_cy_; };
    if (j == 0) {
      if (in_x(cx) && in_y(cy)) visit(cx, cy);
      return;
    }
    const int x0 = std::max(cx - j, min_cx_), x1 = std::min(cx + j, max_cx_);
    if (in_y(cy - j))
      for (int x = x0; x <= x1; ++x) visit(x, cy - j);
    if (in_y(cy + j))
      for (int x = x0; x <= x1; ++x) visit(x, cy + j);
    const int y0 = std::max(cy - j + 1, min_cy_), y1 = std::min(cy + j - 1, max_cy_);
    if (in_x(cx - j))
      for (int y = y0; y <= y1; ++y) visit(cx - j, y);
    if (in_x(cx + j))
      for (int y = y0; y <= y1; ++y) visit(cx + j, y);
  }
  double distance2(const T& data, const Point& q, std::uint32_t index) const {
    if (!point_) {
      const double d = this->distFun_(data, items_[index].data);
      return d * d;
    }
    const double dx = items_[index].p[0] - q[0], dy = items_[index].p[1] - q[1];
    return dx * dx + dy * dy;
  }
  /// Keeps the k best entries in heap_ (a max-heap).
  void offer(const Point& q, std::uint32_t index, std::size_t k) const {
    push({{distance2(items_[index].data, q, index), index}, index}, k);
  }
  void push(const Entry& entry, std::size_t k) const {
    if (heap_.size() < k) {
      heap_.push_back(entry);
      std::push_heap(heap_.begin(), heap_.end());
    } else if (entry < heap_.front()) {
      std::pop_heap(heap_.begin(), heap_.end());
      heap_.back() = entry;
      std::push_heap(heap_.begin(), heap_.end());
    }
  }
  void linearK(const T& data, std::size_t k) const {
    const Point q = point_ ? point_(data) : Point{0.0, 0.0};
    for (std::uint32_t i = 0; i < items_.size(); ++i)
      if (!items_[i].removed) push({{distance2(data, q, i), i}, i}, k);
  }

  double cell_m_ = 1.0, inv_cell_ = 1.0;
  PointFunction point_;
  std::vector<Item> items_;  // in insertion order; removed ones stay, flagged
  std::vector<std::vector<std::uint32_t>> cells_;  // row-major over [gx0_, +gnx_) x [gy0_, +gny_)
  int gx0_ = 0, gy0_ = 0, gnx_ = 0, gny_ = 0;
  bool too_spread_ = false;  // the points' cells would need more than kMaxCells buckets
  std::size_t live_ = 0;
  bool have_bounds_ = false;
  int min_cx_ = 0, max_cx_ = 0, min_cy_ = 0, max_cy_ = 0;
  mutable std::vector<Entry> heap_;  // query scratch
};

}  // namespace ctxsar::robot
