#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/world/grid.hpp>
#include <limits>

using ctxsar::world::Cell;
using ctxsar::world::GridGeometry;

namespace {

GridGeometry geometry() {
  GridGeometry g;
  g.width = 4;
  g.height = 3;
  g.resolution_m = 0.5;
  g.origin_x_m = 1.0;
  g.origin_y_m = -2.0;
  return g;
}

}  // namespace

TEST(GridGeometry, CellAtFollowsTheLowerLeftOrigin) {
  const GridGeometry g = geometry();
  EXPECT_EQ(g.cellAt(1.0, -2.0), (Cell{0, 0}));
  EXPECT_EQ(g.cellAt(1.49, -1.51), (Cell{0, 0}));
  EXPECT_EQ(g.cellAt(1.5, -1.5), (Cell{1, 1}));
  EXPECT_EQ(g.cellAt(2.99, -0.51), (Cell{3, 2}));
}

TEST(GridGeometry, OffTheGridIsNullopt) {
  const GridGeometry g = geometry();
  EXPECT_FALSE(g.cellAt(0.99, -1.0));
  EXPECT_FALSE(g.cellAt(1.2, -2.01));
  EXPECT_FALSE(g.cellAt(3.0, -1.0));  // the right edge belongs to no cell
  EXPECT_FALSE(g.cellAt(1.2, -0.5));
  EXPECT_FALSE(g.cellAt(std::numeric_limits<double>::quiet_NaN(), -1.0));
  EXPECT_FALSE(g.cellAt(1e300, -1.0));
}

TEST(GridGeometry, CellCentreRoundTrips) {
  const GridGeometry g = geometry();
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      double x = 0, y = 0;
      g.cellCentre({ix, iy}, x, y);
      EXPECT_DOUBLE_EQ(x, 1.0 + 0.5 * ix + 0.25);
      EXPECT_DOUBLE_EQ(y, -2.0 + 0.5 * iy + 0.25);
      EXPECT_EQ(g.cellAt(x, y), (Cell{ix, iy}));
      EXPECT_EQ(g.index({ix, iy}), static_cast<std::size_t>(iy * 4 + ix));
    }
  }
  EXPECT_TRUE(g.contains({3, 2}));
  EXPECT_FALSE(g.contains({4, 0}));
  EXPECT_FALSE(g.contains({0, -1}));
}
