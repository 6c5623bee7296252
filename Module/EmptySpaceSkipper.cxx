// SPDX-License-Identifier: BSD-3-Clause
#include "EmptySpaceSkipper.h"

#include <chrono>

namespace bvhv
{

namespace
{

double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool sameClustering(const ClusteringConfig& a, const ClusteringConfig& b)
{
  return a.method == b.method && a.largestCube == b.largestCube &&
    a.maxEmptyFraction == b.maxEmptyFraction;
}

} // namespace

EmptySpaceSkipper::EmptySpaceSkipper(ParallelFor parallel)
  : Parallel(std::move(parallel))
{
}

void EmptySpaceSkipper::setRegionGrid(RegionGrid grid)
{
  this->Grid = std::move(grid);
  this->Valid = false;
}

bool EmptySpaceSkipper::update(const ActivityParams& params, const ClusteringConfig& clustering)
{
  auto t0 = std::chrono::steady_clock::now();
  ActivityMask mask = computeActivity(this->Grid, params, this->Parallel);
  this->Timings.activityMs = msSince(t0);
  this->Counters.activityPasses++;
  if (this->Valid && mask == this->Activity && sameClustering(clustering, this->LastClustering))
  {
    return false; // same bits, same boxes: nothing downstream changes
  }
  this->Activity = std::move(mask);
  this->ActiveCount = this->Activity.activeCount();
  this->LastClustering = clustering;

  t0 = std::chrono::steady_clock::now();
  this->Boxes = clusterRegions(this->Activity, clustering, this->Parallel);
  this->Timings.clusteringMs = msSince(t0);
  this->Counters.clusterPasses++;

  t0 = std::chrono::steady_clock::now();
  this->VoxelBoxes.resize(this->Boxes.size());
  for (std::size_t i = 0; i < this->Boxes.size(); ++i)
  {
    this->VoxelBoxes[i] =
      voxelBounds(this->Boxes[i], this->Grid.regionSize(), this->Grid.volumeDims());
  }
  this->Linear = linearize(buildBvh(this->VoxelBoxes, this->Parallel));
  this->Timings.bvhMs = msSince(t0);
  this->Counters.bvhBuilds++;
  this->Valid = true;
  return true;
}

std::size_t EmptySpaceSkipper::memoryBytes() const
{
  return this->Grid.memoryBytes() + this->Activity.words().size() * sizeof(std::uint64_t) +
    this->Boxes.size() * sizeof(RegionBox) + this->VoxelBoxes.size() * sizeof(VoxelBox) +
    this->Linear.memoryBytes();
}

} // namespace bvhv
