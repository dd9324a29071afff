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
  /// OccupancyOcTreeBase::updateNodeRecurs with lazy_eval, written as a loop: the same children
  /// created (or a pruned node expanded) on the way down, the same log-odds update and clamping
  /// at the leaf; only the recursion's sixteen calls are gone. With OctoMap's change detection
  /// on (the mapper never turns it on), OctoMap's own recursion runs, which tracks the changes.
  void updateLeaf(const octomap::OcTreeKey& key, bool occupied) {
    const float update = occupied ? prob_hit_log : prob_miss_log;
    bool just_created = false;
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      just_created = true;
    }
    if (use_change_detection) {
      updateNodeRecurs(root, just_created, key, 0, update, /*lazy_eval=*/true);
      return;
    }
    octomap::OcTreeNode* node = root;
    for (unsigned int depth = 0; depth < tree_depth; ++depth) {
      const unsigned int pos =
          octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - depth));
      bool created = false;
      if (!nodeChildExists(node, pos)) {
        if (!nodeHasChildren(node) && !just_created) {
          expandNode(node);  // a pruned node: eight copies of it
        } else {
          createNodeChild(node, pos);
          created = true;
        }
      }
      node = getNodeChild(node, pos);
      just_created = created;
    }
    updateNodeLogOdds(node, update);
  }
};

}  // namespace ctxsar::robot
