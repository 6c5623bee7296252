// SPDX-License-Identifier: BSD-3-Clause
#include "EmptySpaceSkipper.h"

#include <chrono>
#include <stdexcept>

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
    a.maxEmptyFraction == b.maxEmptyFraction && a.blockFactor == b.blockFactor;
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

  const int factor = clustering.blockFactor;
  if (factor < 1)
  {
    throw std::invalid_argument("EmptySpaceSkipper: blockFactor must be >= 1");
  }
  t0 = std::chrono::steady_clock::now();
  this->Boxes = factor == 1
    ? clusterRegions(this->Activity, clustering, this->Parallel)
    : clusterRegions(reduceActivity(this->Activity, factor), clustering, this->Parallel);
  this->Timings.clusteringMs = msSince(t0);
  this->Counters.clusterPasses++;

  t0 = std::chrono::steady_clock::now();
  const glm::ivec3 size = this->Grid.regionSize();
  const glm::ivec3 dims = this->Grid.volumeDims();
  // Every box holds an active block, every active block an active region,
  // so no tight box is empty.
  this->VoxelBoxes.resize(this->Boxes.size());
  for (std::size_t i = 0; i < this->Boxes.size(); ++i)
  {
    this->VoxelBoxes[i] = factor == 1
      ? voxelBounds(this->Boxes[i], size, dims)
      : tightVoxelBounds(this->Boxes[i], factor, this->Activity, size, dims);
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
