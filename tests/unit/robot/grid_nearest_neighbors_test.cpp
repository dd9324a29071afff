#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "grid_nearest_neighbors.hpp"

namespace ctxsar::robot {
namespace {

struct P {
  double x, y;
};
using NN = GridNearestNeighbors<const P*>;

NN::Point pointOf(const P* const& p) { return {p->x, p->y}; }

/// The reference: every point, sorted by distance, ties by insertion order.
std::vector<const P*> bruteK(const std::vector<P>& pts, const std::vector<bool>& removed,
                             const P& q, std::size_t k) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!removed[i]) idx.push_back(i);
  auto d2 = [&](std::size_t i) {
    const double dx = pts[i].x - q.x, dy = pts[i].y - q.y;
    return dx * dx + dy * dy;
  };
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return d2(a) < d2(b); });
  idx.resize(std::min(k, idx.size()));
  std::vector<const P*> out;
  for (auto i : idx) out.push_back(&pts[i]);
  return out;
}

NN makeNN(double cell_m) {
  NN nn;
  nn.configure(cell_m, pointOf);
  nn.setDistanceFunction(
      [](const P* const& a, const P* const& b) { return std::hypot(a->x - b->x, a->y - b->y); });
  return nn;
}

TEST(GridNearestNeighbors, KNearestEqualsALinearScanOnClusteredAndSparsePoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> wide(-40.0, 40.0), cluster(2.0, 3.0);
  std::vector<P> pts;
  for (int i = 0; i < 1500; ++i) pts.push_back({cluster(rng), cluster(rng)});
  for (int i = 0; i < 500; ++i) pts.push_back({wide(rng), wide(rng)});
  pts.push_back(pts[7]);  // an exact duplicate: ties go to the older point
  std::vector<bool> removed(pts.size(), false);
  NN nn = makeNN(0.5);
  std::vector<const P*> got;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    nn.add(&pts[i]);
    if (i % 97 != 0 && i + 1 != pts.size()) continue;  // query as the tree grows
    std::vector<bool> now(removed.begin(), removed.begin() + static_cast<long>(i + 1));
    std::vector<P> prefix(pts.begin(), pts.begin() + static_cast<long>(i + 1));
    for (int t = 0; t < 20; ++t) {
      const P q{t % 2 ? wide(rng) : cluster(rng), t % 2 ? wide(rng) : cluster(rng)};
      for (std::size_t k : {1u, 7u, 40u, 250u}) {
        nn.nearestK(&q, k, got);
        const auto want = bruteK(prefix, now, q, k);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t j = 0; j < want.size(); ++j)
          EXPECT_EQ(got[j] - pts.data(), want[j] - prefix.data()) << "k " << k << " rank " << j;
      }
    }
  }
  EXPECT_EQ(nn.nearest(&pts[7]), &pts[7]);
  EXPECT_EQ(nn.size(), pts.size());
}

TEST(GridNearestNeighbors, RadiusQueriesAndRemovalMatchALinearScan) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<P> pts(800);
  for (auto& p : pts) p = {u(rng), u(rng)};
  std::vector<bool> removed(pts.size(), false);
  NN nn = makeNN(0.4);
  for (const auto& p : pts) nn.add(&p);
  for (std::size_t i = 0; i < pts.size(); i += 3) {
    EXPECT_TRUE(nn.remove(&pts[i]));
    removed[i] = true;
  }
  EXPECT_FALSE(nn.remove(&pts[0]));  // already gone
  std::vector<const P*> got, listed;
  nn.list(listed);
  EXPECT_EQ(listed.size(), nn.size());
  for (int t = 0; t < 50; ++t) {
    const P q{u(rng), u(rng)};
    const double r = 0.1 + 0.05 * t;
    nn.nearestR(&q, r, got);
    std::vector<const P*> want;
    for (auto* p : bruteK(pts, removed, q, pts.size()))
      if (std::hypot(p->x - q.x, p->y - q.y) <= r) want.push_back(p);
    EXPECT_EQ(got, want) << "radius " << r;
    nn.nearestK(&q, 30, got);
    EXPECT_EQ(got, bruteK(pts, removed, q, 30));
  }
}

// A query far from the points starts at the first ring that reaches their bounds and reads
// only the rings' cells within them: the answers must still be every nearest point (a search
// that starts one ring too far, or clips one cell too many, misses the points on the edge).
TEST(GridNearestNeighbors, QueriesOutsideThePointsBoundsGetExactAnswers) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> strip_x(0.0, 12.0), strip_y(4.0, 4.6), q(-30.0, 40.0);
  std::vector<P> pts(600);
  for (auto& p : pts) p = {strip_x(rng), strip_y(rng)};
  std::vector<bool> removed(pts.size(), false);
  NN nn = makeNN(0.5);
  for (const auto& p : pts) nn.add(&p);
  for (std::size_t i = 0; i < pts.size(); i += 5) {
    ASSERT_TRUE(nn.remove(&pts[i]));
    removed[i] = true;
  }
  std::vector<const P*> got;
  for (int t = 0; t < 400; ++t) {
    const P at{q(rng), q(rng)};
    for (std::size_t k : {1u, 5u, 60u}) {
      nn.nearestK(&at, k, got);
      EXPECT_EQ(got, bruteK(pts, removed, at, k)) << "k " << k << " at " << at.x << ", " << at.y;
    }
    const auto all = bruteK(pts, removed, at, pts.size());
    const auto dist = [&](const P* p) { return std::hypot(p->x - at.x, p->y - at.y); };
    const double r = (dist(all[3]) + dist(all[4])) / 2.0;  // about the 4 nearest, off the edge
    nn.nearestR(&at, r, got);
    std::vector<const P*> want;
    for (auto* p : all)
      if (dist(p) <= r) want.push_back(p);
    EXPECT_EQ(got, want) << "radius " << r;
  }
}

TEST(GridNearestNeighbors, PointsTooSpreadForTheBucketArrayStillGetExactAnswers) {
  // 1 cm buckets over points 2 km apart would need 4e10 buckets: past the dense array's limit
  // (2^20), every query is a linear scan, with the same answers (and the points before the
  // switch kept).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> near(0.0, 1.0), far(-1000.0, 1000.0);
  std::vector<P> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({near(rng), near(rng)});
  for (int i = 0; i < 300; ++i) pts.push_back({far(rng), far(rng)});
  std::vector<bool> removed(pts.size(), false);
  NN nn = makeNN(0.01);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    nn.add(&pts[i]);
    if (i == 299) {  // still dense here: check once before the far points arrive
      std::vector<P> prefix(pts.begin(), pts.begin() + 300);
      std::vector<bool> none(300, false);
      std::vector<const P*> got;
      const P q{0.5, 0.5};
      nn.nearestK(&q, 10, got);
      const auto want = bruteK(prefix, none, q, 10);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t j = 0; j < want.size(); ++j)
        EXPECT_EQ(got[j] - pts.data(), want[j] - prefix.data());
    }
  }
  for (std::size_t i = 0; i < pts.size(); i += 4) {
    EXPECT_TRUE(nn.remove(&pts[i]));
    removed[i] = true;
  }
  std::vector<const P*> got;
  for (int t = 0; t < 40; ++t) {
    const P q{t % 2 ? far(rng) : near(rng), t % 2 ? far(rng) : near(rng)};
    nn.nearestK(&q, 25, got);
    EXPECT_EQ(got, bruteK(pts, removed, q, 25));
    nn.nearestR(&q, 0.3, got);
    std::vector<const P*> want;
    for (auto* p : bruteK(pts, removed, q, pts.size()))
      if (std::hypot(p->x - q.x, p->y - q.y) <= 0.3) want.push_back(p);
    EXPECT_EQ(got, want);
  }
  EXPECT_EQ(nn.size(), pts.size() - 150);
}

TEST(GridNearestNeighbors, UnconfiguredFallsBackToTheDistanceFunction) {
  std::vector<P> pts{{0, 0}, {5, 0}, {1, 1}, {-2, 0}};
  NN nn;
  nn.setDistanceFunction(
      [](const P* const& a, const P* const& b) { return std::hypot(a->x - b->x, a->y - b->y); });
  for (const auto& p : pts) nn.add(&p);
  const P q{0.9, 0.9};
  std::vector<const P*> got;
  nn.nearestK(&q, 2, got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], &pts[2]);
  EXPECT_EQ(got[1], &pts[0]);
  nn.clear();
  EXPECT_EQ(nn.size(), 0u);
  nn.nearestK(&q, 2, got);
  EXPECT_TRUE(got.empty());
}

}  // namespace
}  // namespace ctxsar::robot
