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
#include <unordered_map>
#include <utility>
#include <vector>

namespace ctxsar::robot {

/// Drop-in for OMPL's default GNAT in RRT* and RRTConnect trees of 2-D states
/// (docs/performance.md, "Planning"). Answers are exact: the same neighbours, in the same order,
/// as a linear scan under Euclidean distance on the points that `configure`'s function returns,
/// ties broken by insertion order (so a run never depends on addresses). Until configure() is
/// called (or while it holds few points) every query is a linear scan.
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
    cells_[key(cx, cy)].push_back(index);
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
      if (point_) {
        const auto [cx, cy] = cellOf(item.p);
        auto& bucket = cells_[key(cx, cy)];
        bucket.erase(std::find(bucket.begin(), bucket.end(), static_cast<std::uint32_t>(i)));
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
    if (!point_ || live_ <= kLinearBelow) {
      linearK(data, k);
    } else {
      const Point q = point_(data);
      const auto [cx, cy] = cellOf(q);
      const double edge = edgeDistance(q, cx, cy);
      for (int j = 0;; ++j) {
        if (j > 0 && heap_.size() == k) {
          const double lb = (j - 1) * cell_m_ + edge;
          if (lb * lb > heap_.front().first.first) break;
        }
        if (coversBounds(cx, cy, j - 1)) break;  // every point was seen
        if (static_cast<std::size_t>(2 * j + 1) * (2 * j + 1) > 2 * live_) {
          heap_.clear();  // a ring as large as the tree: a scan is cheaper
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
    if (!point_ || live_ <= kLinearBelow) {
      const Point q = point_ ? point_(data) : Point{0.0, 0.0};
      for (std::uint32_t i = 0; i < items_.size(); ++i)
        if (!items_[i].removed) take(i, distance2(data, q, i));
    } else {
      const Point q = point_(data);
      const auto [cx, cy] = cellOf(q);
      const double edge = edgeDistance(q, cx, cy);
      for (int j = 0;; ++j) {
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

  std::pair<int, int> cellOf(const Point& p) const {
    return {static_cast<int>(std::floor(p[0] * inv_cell_)),
            static_cast<int>(std::floor(p[1] * inv_cell_))};
  }
  static std::int64_t key(int cx, int cy) {
    return (static_cast<std::int64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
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
  /// Calls f(index) for every point in the cells at Chebyshev distance exactly j from (cx, cy).
  template <typename F>
  void forRing(int cx, int cy, int j, F&& f) const {
    auto visit = [&](int x, int y) {
      if (x < min_cx_ || x > max_cx_ || y < min_cy_ || y > max_cy_) return;
      const auto it = cells_.find(key(x, y));
      if (it == cells_.end()) return;
      for (const std::uint32_t index : it->second) f(index);
    };
    if (j == 0) {
      visit(cx, cy);
      return;
    }
    for (int x = cx - j; x <= cx + j; ++x) {
      visit(x, cy - j);
      visit(x, cy + j);
    }
    for (int y = cy - j + 1; y <= cy + j - 1; ++y) {
      visit(cx - j, y);
      visit(cx + j, y);
    }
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
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells_;
  std::size_t live_ = 0;
  bool have_bounds_ = false;
  int min_cx_ = 0, max_cx_ = 0, min_cy_ = 0, max_cy_ = 0;
  mutable std::vector<Entry> heap_;  // query scratch
};

}  // namespace ctxsar::robot
