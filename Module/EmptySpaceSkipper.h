// SPDX-License-Identifier: BSD-3-Clause
/// @file EmptySpaceSkipper.h
/// @brief The incremental per-TF pipeline: activity -> clusters -> BVH -> GPU layout.
///
/// Owns the per-volume RegionGrid and everything derived per TF. update()
/// always recomputes the activity bits (cheap, O(regions)); it re-clusters and
/// rebuilds the BVH only when the bits changed or the clustering settings did.
/// The counters let callers (and tests) see exactly which work ran.
#pragma once

#include "Activity.h"
#include "Bvh.h"
#include "Clustering.h"
#include "LinearBvh.h"
#include "Parallel.h"
#include "RegionGrid.h"

#include <cstddef>
#include <vector>

namespace bvhv
{

struct SkipperCounters
{
  unsigned long long activityPasses = 0;
  unsigned long long clusterPasses = 0;
  unsigned long long bvhBuilds = 0;
};

struct SkipperTimings
{
  /// Milliseconds of the last pass of each kind.
  double activityMs = 0.0;
  double clusteringMs = 0.0;
  double bvhMs = 0.0;
};

class EmptySpaceSkipper
{
public:
  explicit EmptySpaceSkipper(ParallelFor parallel = threadParallelFor());

  /// Per-volume: replaces the region grid; the next update() rebuilds all.
  void setRegionGrid(RegionGrid grid);
  const RegionGrid& regionGrid() const { return this->Grid; }

  /// Per-TF: returns true when the BVH changed.
  bool update(const ActivityParams& params, const ClusteringConfig& clustering);

  const ActivityMask& activity() const { return this->Activity; }
  /// The clusters, in regions (blockFactor 1) or in blocks of blockFactor^3
  /// regions; voxelBoxes()[i] is box i's voxel bounds (shrunk to its active
  /// regions when blockFactor > 1), the boxes the BVH holds.
  const std::vector<RegionBox>& boxes() const { return this->Boxes; }
  const std::vector<VoxelBox>& voxelBoxes() const { return this->VoxelBoxes; }
  const LinearBvh& bvh() const { return this->Linear; }
  std::size_t activeRegions() const { return this->ActiveCount; }

  const SkipperCounters& counters() const { return this->Counters; }
  const SkipperTimings& timings() const { return this->Timings; }

  /// Bytes held by the grid, bits, boxes and node array.
  std::size_t memoryBytes() const;

private:
  ParallelFor Parallel;
  RegionGrid Grid;
  ActivityMask Activity;
  std::size_t ActiveCount = 0;
  bool Valid = false;
  ClusteringConfig LastClustering;
  std::vector<RegionBox> Boxes;
  std::vector<VoxelBox> VoxelBoxes;
  LinearBvh Linear;
  SkipperCounters Counters;
  SkipperTimings Timings;
};

} // namespace bvhv
