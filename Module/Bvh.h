// SPDX-License-Identifier: BSD-3-Clause
/// @file Bvh.h
/// @brief Per-TF work, step 3: a bounding volume hierarchy over cluster boxes.
///
/// Boxes are closed integer boxes in voxel index space (see RegionGrid.h), so
/// every bound is exact. The builder is top-down binned SAH (12 bins on
/// each axis over box centroids) with one box per leaf; below depth
/// `kMedianSplitDepth` it splits at the object median instead, which bounds
/// the depth by kMedianSplitDepth + log2(boxes) < kMaxBvhDepth.
/// This is the build form; LinearBvh.h holds the layout the GPU reads.
#pragma once

#include "Clustering.h"
#include "Parallel.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace bvhv
{

class RegionGrid;

/// Closed integer box [lo, hi] in voxel index space.
struct VoxelBox
{
  glm::ivec3 lo{ 0 };
  glm::ivec3 hi{ -1 };
};

/// Voxel-space bounds of a region box of `grid`: [lo*S, min(hi*S, dims-1)].
VoxelBox voxelBounds(const RegionBox& box, glm::ivec3 regionSize, glm::ivec3 volumeDims);

/// `box` is in blocks of `factor`^3 regions of `fine` (regions of
/// `regionSize` voxels): the union of the closed voxel boxes of the active
/// regions inside it, an empty box (lo > hi) when none is. Every sample that
/// an active region bounds lies inside it, so it replaces voxelBounds(box,
/// factor * regionSize, ...) losslessly.
VoxelBox tightVoxelBounds(const RegionBox& box, int factor, const ActivityMask& fine,
  glm::ivec3 regionSize, glm::ivec3 volumeDims);

/// Appends, for every box touching the first voxel layer (index 0) of some
/// axes, a copy moved to the last layer (dims - 1) of each non-empty subset
/// of those axes (up to 7 copies; axes of one voxel are left out).
void wrapLowFaces(std::vector<VoxelBox>& boxes, glm::ivec3 volumeDims);

constexpr int kMedianSplitDepth = 32;
constexpr int kMaxBvhDepth = 64;

struct BvhNode
{
  VoxelBox bounds;
  /// Children (interior) or -1 (leaf).
  int left = -1;
  int right = -1;
  /// Index into the box list (leaf) or -1 (interior).
  int box = -1;
};

struct Bvh
{
  /// Depth-first order: node 0 is the root and an interior node's left child
  /// follows it directly.
  std::vector<BvhNode> nodes;
  /// Longest root-to-leaf path, in nodes (1 for a single leaf).
  int depth = 0;
};

/// Builds the hierarchy over `boxes` (empty list -> empty Bvh). The top
/// levels are built serially, the subtrees below them through `parallel`;
/// the tree is the same whatever the thread count.
Bvh buildBvh(const std::vector<VoxelBox>& boxes, const ParallelFor& parallel = serialFor());

/// Checks the invariants a traversal relies on; returns an empty string when
/// they hold, else what is wrong: children inside parents, every box in one
/// leaf, depth-first order, depth <= kMaxBvhDepth.
std::string validateBvh(const Bvh& bvh, const std::vector<VoxelBox>& boxes);

} // namespace bvhv
