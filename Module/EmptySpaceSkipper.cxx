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
    a.maxEmptyFraction == b.maxEmptyFraction && a.blockFactor == b.blockFactor &&
    a.wrapLowFaces == b.wrapLowFaces && a.collapseAreaRatio == b.collapseAreaRatio;
}

} // namespace

EmptySpaceSkipper::EmptySpaceSkipper(ParallelFor parallel)
  : Parallel(std::move(parallel))
{
}

void EmptySpaceSkipper::setRegionGrid(RegionGrid grid)
{
  this->Grid = std::move(grid);
  for (auto& owner : this->States)
  {
    owner.second = State{}; // derived from the old grid
  }
}

void EmptySpaceSkipper::select(const void* owner)
{
  this->States[owner]; // created empty the first time
  this->CurrentOwner = owner;
}

void EmptySpaceSkipper::drop(const void* owner)
{
  auto it = this->States.find(owner);
  if (it == this->States.end())
  {
    return;
  }
  if (owner == nullptr)
  {
    it->second = State{}; // nullptr's state always exists
    return;
  }
  this->States.erase(it);
  if (owner == this->CurrentOwner)
  {
    this->CurrentOwner = nullptr;
  }
}

bool EmptySpaceSkipper::update(const ActivityParams& params, const ClusteringConfig& clustering)
{
  State& s = this->current();
  auto t0 = std::chrono::steady_clock::now();
  ActivityMask mask = computeActivity(this->Grid, params, this->Parallel);
  this->Timings.activityMs = msSince(t0);
  this->Counters.activityPasses++;
  if (s.Valid && mask == s.Activity && sameClustering(clustering, s.LastClustering))
  {
    return false; // same bits, same boxes: nothing downstream changes
  }
  s.Valid = false; // until the boxes and BVH below match the new bits
  s.Activity = std::move(mask);
  s.ActiveCount = s.Activity.activeCount();
  s.LastClustering = clustering;

  const int factor = clustering.blockFactor;
  if (factor < 1)
  {
    throw std::invalid_argument("EmptySpaceSkipper: blockFactor must be >= 1");
  }
  t0 = std::chrono::steady_clock::now();
  s.Boxes = factor == 1
    ? clusterRegions(s.Activity, clustering, this->Parallel)
    : clusterRegions(reduceActivity(s.Activity, factor), clustering, this->Parallel);
  this->Timings.clusteringMs = msSince(t0);
  this->Counters.clusterPasses++;

  t0 = std::chrono::steady_clock::now();
  const glm::ivec3 size = this->Grid.regionSize();
  const glm::ivec3 dims = this->Grid.volumeDims();
  // Every box holds an active block, every active block an active region,
  // so no tight box is empty.
  s.VoxelBoxes.resize(s.Boxes.size());
  for (std::size_t i = 0; i < s.Boxes.size(); ++i)
  {
    s.VoxelBoxes[i] = factor == 1
      ? voxelBounds(s.Boxes[i], size, dims)
      : tightVoxelBounds(s.Boxes[i], factor, s.Activity, size, dims);
  }
  if (clustering.wrapLowFaces)
  {
    wrapLowFaces(s.VoxelBoxes, dims);
  }
  s.Linear = collapseForArrayWalk(
    linearize(buildBvh(s.VoxelBoxes, this->Parallel)), clustering.collapseAreaRatio);
  this->Timings.bvhMs = msSince(t0);
  this->Counters.bvhBuilds++;
  s.Build = ++this->LastBuild; // unique: the counter never goes back
  s.Valid = true;
  return true;
}

bool EmptySpaceSkipper::adopt(const EmptySpaceSkipper& from, const ClusteringConfig& clustering)
{
  const State& f = from.current();
  const RegionGrid& g = from.regionGrid();
  if (!f.Valid || !sameClustering(f.LastClustering, clustering) ||
    g.regionSize() != this->Grid.regionSize() || g.config().apron != this->Grid.config().apron ||
    g.volumeDims() != this->Grid.volumeDims() || g.components() != this->Grid.components())
  {
    return false;
  }
  State& s = this->current();
  s.Activity = f.Activity;
  s.ActiveCount = f.ActiveCount;
  s.LastClustering = f.LastClustering;
  s.Boxes = f.Boxes;
  s.VoxelBoxes = f.VoxelBoxes;
  s.Linear = f.Linear;
  s.Build = ++this->LastBuild;
  s.Valid = true;
  return true;
}

std::size_t EmptySpaceSkipper::memoryBytes() const
{
  std::size_t bytes = this->Grid.memoryBytes();
  for (const auto& owner : this->States)
  {
    const State& s = owner.second;
    bytes += s.Activity.words().size() * sizeof(std::uint64_t) + s.Boxes.size() * sizeof(RegionBox) +
      s.VoxelBoxes.size() * sizeof(VoxelBox) + s.Linear.memoryBytes() + s.Tag.capacity();
  }
  return bytes;
}

} // namespace bvhv
