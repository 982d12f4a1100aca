#pragma once
/// A cloud's level of detail (docs/points.md): the surfels merged, level by level, into coarser
/// ones, as the texture pyramid merges texels. Level l + 1 groups level l's nodes by a grid of cell
/// 2^l times the cloud's median radius (wider where the radii are below the spacing) and by the
/// axis their normal leans to most (so the two
/// sides of a thin part stay apart); a group becomes one surfel of the group's total area, its
/// area-weighted position, normal and color, and a radius sqrt(kappa A) with kappa the leaves'
/// median r^2 / A (so a node is as wide for its area as a leaf is). A renderer walks down from the
/// roots and takes the first node whose footprint is minified enough, as the texels' level of
/// detail takes the pyramid level whose texels are.

#include <cstdint>
#include <vector>

#include "mesh/data/point_cloud.hpp"

namespace splat {

struct SurfelTree {
  /// Every level's nodes as a cloud: levels[0] is the cloud itself (not stored here: the caller's).
  std::vector<PointCloud> levels;  ///< levels[l - 1] holds level l, l >= 1
  /// children[l - 1][i]: the first and one-past-last index of node i's children in level l - 1
  /// (children are stored contiguously).
  std::vector<std::vector<std::pair<uint32_t, uint32_t>>> children;
  /// The leaves in the order the tree's ranges index them (the level-0 order is regrouped).
  std::vector<uint32_t> leaf_order;
  int level_count() const { return static_cast<int>(levels.size()) + 1; }
};

/// The tree of `cloud`, up to `max_levels` levels above it, stopping when a level shrinks by
/// less than a third or holds fewer than 16 nodes. Deterministic.
SurfelTree build_surfel_tree(const PointCloud& cloud, int max_levels = 12);

}  // namespace splat
