#include <gtest/gtest.h>

#include <random>

#include "lazy_octree.hpp"

namespace ctxsar::robot {
namespace {

// LazyOcTree::updateLeaf (the elevation mapper's update: no search, no inner nodes, no pruning)
// leaves every voxel with exactly the value OcTree::updateNode gives it. Random hits and misses
// in a small box, so that voxels clamp and equal siblings are pruned (and expanded again) often
// in the eager tree; then every voxel of the box is compared, bit for bit.
TEST(LazyOcTree, LeafUpdatesGiveEveryVoxelTheEagerTreesValue) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    octomap::OcTree eager(0.1);
    LazyOcTree lazy(0.1);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> coord(0, 15), height(0, 7);
    std::bernoulli_distribution hit(seed == 1 ? 0.2 : 0.6);
    const octomap::key_type base = 32768 - 8;
    const auto update = [&](int x, int y, int z, bool occupied) {
      const octomap::OcTreeKey key(static_cast<octomap::key_type>(base + x),
                                   static_cast<octomap::key_type>(base + y),
                                   static_cast<octomap::key_type>(base + z));
      eager.updateNode(key, occupied);
      lazy.updateLeaf(key, occupied);
    };
    // Clear the whole box until it clamps (the eager tree prunes it to a few nodes), then
    // random hits and misses (which expand pruned nodes again), then fill the lower half until
    // it clamps occupied (pruned again).
    for (int pass = 0; pass < 12; ++pass)
      for (int x = 0; x < 16; ++x)
        for (int y = 0; y < 16; ++y)
          for (int z = 0; z < 8; ++z) update(x, y, z, false);
    for (int k = 0; k < 8000; ++k) update(coord(rng), coord(rng), height(rng), hit(rng));
    for (int pass = 0; pass < 12; ++pass)
      for (int x = 0; x < 16; ++x)
        for (int y = 0; y < 16; ++y)
          for (int z = 0; z < 4; ++z) update(x, y, z, true);
    for (int k = 0; k < 500; ++k) update(coord(rng), coord(rng), height(rng), hit(rng));
    int known = 0;
    for (int x = 0; x < 16; ++x) {
      for (int y = 0; y < 16; ++y) {
        for (int z = 0; z < 8; ++z) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(base + x),
                                       static_cast<octomap::key_type>(base + y),
                                       static_cast<octomap::key_type>(base + z));
          const octomap::OcTreeNode* a = eager.search(key);
          const octomap::OcTreeNode* b = lazy.search(key);
          ASSERT_EQ(a == nullptr, b == nullptr) << x << " " << y << " " << z;
          if (a == nullptr) continue;
          ASSERT_EQ(a->getLogOdds(), b->getLogOdds()) << x << " " << y << " " << z;
          ++known;
        }
      }
    }
    EXPECT_EQ(known, 16 * 16 * 8);
    // The eager tree pruned clamped, equal siblings; the lazy one kept them all.
    EXPECT_LT(eager.getNumLeafNodes(), lazy.getNumLeafNodes()) << "seed " << seed;
    EXPECT_EQ(lazy.getNumLeafNodes(), 16u * 16u * 8u);
  }
}

}  // namespace
}  // namespace ctxsar::robot
