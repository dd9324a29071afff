#pragma once
// Private to the robot layer: the elevation mapper's OcTree (src/robot/elevation_mapper.cpp).

#include <octomap/OcTree.h>

namespace ctxsar::robot {

/// The OcTree with one more way to update a voxel: without OcTree::updateNode's own search
/// (the caller has already tested that the voxel is not clamped in the update's direction) and
/// lazily, i.e. without refreshing the inner nodes' occupancy (the maximum of their children)
/// and without pruning on the way back up. The leaves then hold exactly the values the eager
/// update gives them: pruning only merges eight existing, equal leaves into their parent (and
/// an update below a pruned node expands it again into eight copies), so every voxel's value,
/// or its absence, is the same in both trees. Everything the mapper reads is a voxel's value
/// (KeySearch stops at a leaf, or at a pruned node, which this tree never has); no one reads an
/// inner node's value. The price is memory: equal neighbours are kept as eight leaves
/// (docs/elevation.md, "Cost per call").
class LazyOcTree : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;
  void updateLeaf(const octomap::OcTreeKey& key, bool occupied) {
    bool created_root = false;
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      created_root = true;
    }
    updateNodeRecurs(root, created_root, key, 0, occupied ? prob_hit_log : prob_miss_log,
                     /*lazy_eval=*/true);
  }
};

}  // namespace ctxsar::robot
