// SPDX-License-Identifier: BSD-3-Clause
/// @file EmptySpaceSkipper.h
/// @brief The incremental per-TF pipeline: activity -> clusters -> BVH -> GPU layout.
///
/// Owns the per-volume RegionGrid and everything derived per TF. update()
/// always recomputes the activity bits (cheap, O(regions)); it re-clusters and
/// rebuilds the BVH only when the bits changed or the clustering settings did.
/// The counters let callers (and tests) see exactly which work ran.
///
/// What is derived per TF is kept per owner: one grid drawn with several TFs
/// (a mapper shared by vtkVolumes whose properties differ) keeps each
/// owner's bits, boxes and BVH, so drawing them in turn rebuilds nothing.
#pragma once

#include "Activity.h"
#include "Bvh.h"
#include "Clustering.h"
#include "LinearBvh.h"
#include "Parallel.h"
#include "RegionGrid.h"

#include <cstddef>
#include <map>
#include <string>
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

  /// Per-volume: replaces the region grid; every owner's next update()
  /// rebuilds all (and its tag is cleared).
  void setRegionGrid(RegionGrid grid);
  const RegionGrid& regionGrid() const { return this->Grid; }

  /// Makes `owner`'s derived state current (an empty one the first time);
  /// the accessors and update() below act on it. An owner is an opaque id
  /// (the mapper passes the vtkVolume it draws); the first one is nullptr.
  void select(const void* owner);
  /// Frees `owner`'s state (nothing when it has none); when it is the
  /// current one, nullptr's becomes current.
  void drop(const void* owner);
  std::size_t ownerCount() const { return this->States.size(); }

  /// Per-TF: returns true when the current owner's BVH changed.
  bool update(const ActivityParams& params, const ClusteringConfig& clustering);
  /// Instead of an update(): copies `from`'s current owner's bits, boxes and
  /// BVH into the current owner (a new build number; the pass counters stay)
  /// when `from` holds a valid state clustered with `clustering` over a grid
  /// of this grid's region edge, apron and volume dims. The caller vouches
  /// that both grids come from the same voxels and that `from` was updated
  /// with the ActivityParams this update() would get. False: nothing copied.
  bool adopt(const EmptySpaceSkipper& from, const ClusteringConfig& clustering);

  /// The caller's name for what the current owner's state was computed from
  /// (the mapper's activity key); empty after setRegionGrid().
  const std::string& tag() const { return this->current().Tag; }
  void setTag(std::string tag) { this->current().Tag = std::move(tag); }
  /// The current owner's BVH build number: unique among all owners of this
  /// skipper, 0 before its first build (a GPU copy is current while its
  /// build number matches).
  unsigned long long build() const { return this->current().Build; }

  const ActivityMask& activity() const { return this->current().Activity; }
  /// The clusters, in regions (blockFactor 1) or in blocks of blockFactor^3
  /// regions; voxelBoxes()[i] is box i's voxel bounds (shrunk to its active
  /// regions when blockFactor > 1), the boxes the BVH holds.
  const std::vector<RegionBox>& boxes() const { return this->current().Boxes; }
  const std::vector<VoxelBox>& voxelBoxes() const { return this->current().VoxelBoxes; }
  const LinearBvh& bvh() const { return this->current().Linear; }
  std::size_t activeRegions() const { return this->current().ActiveCount; }

  const SkipperCounters& counters() const { return this->Counters; }
  const SkipperTimings& timings() const { return this->Timings; }

  /// Bytes held by the grid and every owner's bits, boxes and node array.
  std::size_t memoryBytes() const;

private:
  struct State
  {
    ActivityMask Activity;
    std::size_t ActiveCount = 0;
    bool Valid = false;
    ClusteringConfig LastClustering;
    std::vector<RegionBox> Boxes;
    std::vector<VoxelBox> VoxelBoxes;
    LinearBvh Linear;
    unsigned long long Build = 0;
    std::string Tag;
  };

  ParallelFor Parallel;
  RegionGrid Grid;
  // Every owner's state; CurrentOwner's always exists (nullptr's from the
  // start), so copies and moves need no pointer fix-up.
  std::map<const void*, State> States{ { nullptr, State{} } };
  const void* CurrentOwner = nullptr;
  State& current() { return this->States.find(this->CurrentOwner)->second; }
  const State& current() const { return this->States.find(this->CurrentOwner)->second; }

  SkipperCounters Counters;
  SkipperTimings Timings;
  unsigned long long LastBuild = 0; ///< build numbers handed out (update and adopt)
};

} // namespace bvhv
