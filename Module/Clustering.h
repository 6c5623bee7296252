// SPDX-License-Identifier: BSD-3-Clause
/// @file Clustering.h
/// @brief Per-TF work, step 2: group active regions into boxes.
///
/// Two methods behind one call:
/// - `SatCubes`, the paper's (Ganter & Manzke 2019): a 3D summed-area table
///   over the flags finds fully active cubes, largest first (`largestCube`
///   down to 2, halving), each region clustered once; regions left over
///   become 1-region cubes.
/// - `GreedyBoxes`, ours: boxes of any aspect, grown from the first free active
///   region in raster order along x, then y, then z, over bit rows (64 regions
///   per word operation). Fewer boxes than cubes and no summed-area table.
///   The grid is cut into slabs of 32 region layers (z) clustered
///   concurrently; a box never spans two slabs, so the boxes do not depend
///   on the thread count.
///   With `maxEmptyFraction` f > 0 a box may also take in inactive regions as
///   long as at most a fraction f of its regions are inactive; the empty
///   volume added is then at most f / (1 - f) times the active volume.
/// Both return disjoint boxes; their union is exactly the active regions
/// (f = 0) or a superset within the bound above.
#pragma once

#include "ActivityMask.h"
#include "Parallel.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace bvhv
{

/// A box of regions, half-open in region indices: [lo, hi).
struct RegionBox
{
  glm::ivec3 lo{ 0 };
  glm::ivec3 hi{ 0 };
  /// Active regions inside (== volume unless the box is partial).
  std::uint32_t activeRegions = 0;

  std::uint64_t volume() const
  {
    return static_cast<std::uint64_t>(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  }
};

enum class ClusteringMethod
{
  SatCubes,   ///< the paper's greedy fully-active cubes
  GreedyBoxes ///< ours: greedy boxes of any aspect
};

const char* clusteringMethodName(ClusteringMethod method);

struct ClusteringConfig
{
  ClusteringMethod method = ClusteringMethod::GreedyBoxes;
  /// SatCubes: largest cube edge in regions (the paper: 64); a power of two.
  int largestCube = 64;
  /// GreedyBoxes: most inactive regions a box may hold, as a fraction of its
  /// regions, in [0, 0.9]. 0 = boxes are 100% active.
  double maxEmptyFraction = 0.0;
  /// Regions per block edge that boxes are made of (>= 1). 1: the regions
  /// themselves. F > 1: the mask is reduced to blocks of F^3 regions
  /// (reduceActivity), the blocks are clustered, and each box's voxel bounds
  /// shrink to the active regions inside it (tightVoxelBounds): about the
  /// boxes of regions F times larger, with the bounds of the small ones.
  int blockFactor = 1;
  /// The voxel boxes also get copies on the volume's last voxel layer of
  /// every axis whose first layer they touch (wrapLowFaces in Bvh.h): VTK's
  /// vtkRectilinearGrid lookup reads voxel 0 of an axis for samples past
  /// that axis's last coordinate.
  bool wrapLowFaces = false;
  /// Not the boxes but their tree: the BVH is collapsed for the array-order
  /// walk at this area ratio (collapseForArrayWalk in LinearBvh.h); 1 or
  /// more keeps the binary tree.
  double collapseAreaRatio = 1.0;
};

/// Clusters the active regions of `mask`.
std::vector<RegionBox> clusterRegions(const ActivityMask& mask, const ClusteringConfig& config,
  const ParallelFor& parallel = threadParallelFor());

/// The paper's method (see above).
std::vector<RegionBox> clusterSatCubes(
  const ActivityMask& mask, int largestCube, const ParallelFor& parallel);

/// Ours (see above).
std::vector<RegionBox> clusterGreedyBoxes(
  const ActivityMask& mask, double maxEmptyFraction, const ParallelFor& parallel = serialFor());

} // namespace bvhv
