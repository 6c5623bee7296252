// SPDX-License-Identifier: BSD-3-Clause
#include "SkipCost.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace bvhv
{

namespace
{

/// Linear-filtered table read at scalar s (the shader's lookup, clamp to edge).
float opacityAt(const OpacityTable& t, double s)
{
  const std::size_t n = t.values.size();
  if (n == 0 || !(t.rangeMax > t.rangeMin) || !std::isfinite(s))
  {
    return 0.0f;
  }
  double p = (s - t.rangeMin) / (t.rangeMax - t.rangeMin) * double(n) - 0.5;
  if (std::isnan(p))
  {
    return 0.0f; // a range double arithmetic cannot scale (inf - -inf, inf / inf)
  }
  // Past either end the edge entry is read (clamp to edge); clamped here
  // first, since a double past long's range is UB to convert.
  p = std::clamp(p, -1.0, double(n));
  const double f = std::floor(p);
  const double w = p - f;
  const long last = static_cast<long>(n) - 1;
  const long i0 = std::clamp(static_cast<long>(f), 0L, last);
  const long i1 = std::clamp(static_cast<long>(f) + 1, 0L, last);
  return static_cast<float>((1.0 - w) * t.values[i0] + w * t.values[i1]);
}

} // namespace

float rayEnd(const VolumeView& volume, const OpacityTable& table, const Ray& ray, float lastStep,
  const LinearBvh* skip)
{
  lastStep = std::isnan(lastStep) ? 0.0f : std::clamp(lastStep, 0.0f, kMaxCostSteps);
  if (!volume.data)
  {
    return lastStep;
  }
  const glm::ivec3 hi = volume.dims - 1;
  float alpha = 0.0f;
  const int steps = static_cast<int>(lastStep);
  // Composites step n; true when the ray stops there.
  auto sample = [&](int n, float& stop) {
    const float t = static_cast<float>(n);
    const glm::vec3 p = ray.origin + t * ray.direction;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    {
      stop = t; // a ray no renderer could march: end it here
      return true;
    }
    // Nearest voxel, clamped in float first (a float past int's range is UB to convert).
    const glm::ivec3 i(glm::clamp(glm::floor(p + 0.5f), glm::vec3(0.0f), glm::vec3(hi)));
    const std::size_t element = (std::size_t(i.z) * volume.dims.y + i.y) * volume.dims.x + i.x;
    const float a = opacityAt(table, scalarAt(volume, element));
    alpha += (1.0f - alpha) * a;
    stop = t;
    return alpha > kTerminationOpacity;
  };
  float stop = 0.0f;
  int next = 0; // ranges come in order; no step is read twice
  auto march = [&](int first, int last) {
    for (int n = std::max(next, first); n <= last; ++n)
    {
      if (sample(n, stop))
      {
        return true;
      }
    }
    next = std::max(next, last + 1);
    return false;
  };
  const glm::vec3 far = ray.origin + lastStep * ray.direction;
  const bool finite = std::isfinite(far.x) && std::isfinite(far.y) && std::isfinite(far.z) &&
    std::isfinite(ray.origin.x) && std::isfinite(ray.origin.y) && std::isfinite(ray.origin.z);
  Interval inside;
  if (skip && finite && !skip->nodes.empty() &&
    intersectBox(ray, glm::vec3(0.0f), glm::vec3(hi), 0.0f, lastStep, inside))
  {
    // Inside the volume only the steps inside the boxes are read: a step
    // outside every box lies in inactive regions, whose value ranges
    // (aprons included) read zero opacity at the nearest voxel too, so it
    // leaves alpha as it is. Every interval is padded by a step each side
    // (float rounding of its ends), and so is the volume's box; steps
    // outside the volume (clamped edge voxels) are all read.
    const int inFirst = static_cast<int>(std::ceil(inside.enter)) + 1;
    const int inLast = static_cast<int>(std::floor(inside.exit)) - 1;
    if (march(0, std::min(steps, inFirst - 1)))
    {
      return stop;
    }
    // Every leaf in one stackless walk (not a query per interval: dense
    // volumes have hundreds of small boxes per ray), merged across gaps of
    // up to two steps (reading a step more costs less than a range).
    std::vector<Interval> leaves;
    firstLeaves(*skip, ray, 0.0f, lastStep, std::numeric_limits<int>::max(), leaves);
    mergeIntervals(leaves, 2.0f);
    for (const Interval& iv : leaves)
    {
      if (march(std::max(inFirst, static_cast<int>(std::floor(iv.enter)) - 1),
            std::min(inLast, static_cast<int>(std::ceil(iv.exit)) + 1)))
      {
        return stop;
      }
    }
    if (march(std::max(0, inLast + 1), steps))
    {
      return stop;
    }
    return lastStep;
  }
  return march(0, steps) ? stop : lastStep;
}

SkipCounts walkLikeTheShader(const LinearBvh& bvh, const Ray& ray, float lastStep, float end,
  const SkipLoopConfig& config)
{
  lastStep = std::isnan(lastStep) ? 0.0f : std::clamp(lastStep, 0.0f, kMaxCostSteps);
  end = std::isnan(end) ? lastStep : std::clamp(end, 0.0f, lastStep);
  SkipCounts c;
  std::vector<Interval> leaves;
  float current = 0.0f; // the step the ray is at (g_currentT)
  // bvhCollect: the first K leaves ahead of `current`, merged.
  auto collect = [&](bool& more) {
    Ray from{ ray.origin + current * ray.direction, ray.direction };
    TraversalCounters tc;
    more = firstLeaves(bvh, from, 0.0f, lastStep - current + 1.0f, config.k, leaves, &tc);
    c.nodes += static_cast<double>(tc.nodesVisited);
    c.queries += 1.0;
    mergeIntervals(leaves, config.mergeGap);
    for (Interval& iv : leaves)
    {
      iv.enter += current;
      iv.exit += current;
    }
  };
  bool more = false;
  collect(more);
  std::size_t next = 0;
  while (current <= end)
  {
    if (next >= leaves.size() && more && config.inLoopRequery)
    {
      collect(more);
      next = 0;
    }
    if (next >= leaves.size())
    {
      if (more)
      {
        c.samples += std::floor(end - current) + 1.0f; // every remaining sample
      }
      break;
    }
    const Interval iv = leaves[next++];
    c.intervals += 1.0;
    current = std::max(current, std::ceil(iv.enter) - config.padSteps);
    if (current > end)
    {
      break;
    }
    const float last = std::min(std::floor(iv.exit) + config.padSteps, std::floor(end));
    if (last >= current)
    {
      c.samples += last - current + 1.0f;
    }
    current = std::max(current, last + 1.0f);
  }
  return c;
}

void computeRayEnds(const VolumeView& volume, const OpacityTable* table, std::vector<CostRay>& rays,
  const ParallelFor& parallel, const LinearBvh* skip)
{
  parallel(rays.size(), 64, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
    {
      CostRay& r = rays[i];
      r.end = table ? rayEnd(volume, *table, r.ray, r.last, skip) : r.last;
    }
  });
}

SkipCounts countRays(const LinearBvh& bvh, const std::vector<CostRay>& rays,
  const SkipLoopConfig& config, const ParallelFor& parallel)
{
  // One slot per ray: any chunking (vtkSMPTools' TBB backend splits as it
  // likes) writes disjoint slots.
  std::vector<SkipCounts> perRay(rays.size());
  parallel(rays.size(), 64, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
    {
      perRay[i] = walkLikeTheShader(bvh, rays[i].ray, rays[i].last, rays[i].end, config);
    }
  });
  SkipCounts total;
  for (const SkipCounts& c : perRay)
  {
    total += c;
  }
  return total;
}

RegionSizeChooser::RegionSizeChooser(ParallelFor parallel)
  : Parallel(std::move(parallel))
{
}

void RegionSizeChooser::reset()
{
  this->Candidates.clear();
}

RegionChoice RegionSizeChooser::choose(const VolumeView& view, const ActivityParams& params,
  std::vector<CostRay>& rays, const RegionChoiceConfig& config, const OpacityTable* endTable)
{
  RegionChoice choice;
  double best = 0.0;
  bool endsSet = endTable == nullptr;
  for (int size : config.candidates)
  {
    if (size < 1)
    {
      continue;
    }
    const bool tight = config.tightBoxes && tightBoxesApply(view.dims, size);
    const int gridSize = tight ? size / 2 : size;
    if (regionCount(view.dims, gridSize) > kTightRegionLimit)
    {
      continue;
    }
    const auto key = std::make_pair(gridSize, config.apron);
    auto it = this->Candidates.find(key);
    if (it == this->Candidates.end())
    {
      // From the voxels once; the larger candidates by coarsening a held
      // grid whose edge divides theirs (O(regions), the same grid).
      const RegionGrid* finer = nullptr;
      for (const auto& held : this->Candidates)
      {
        if (held.first.second == config.apron && gridSize % held.first.first == 0 &&
          held.second.regionGrid().volumeDims() == view.dims)
        {
          finer = &held.second.regionGrid(); // ascending keys: the last is the coarsest
        }
      }
      RegionGrid grid;
      if (finer)
      {
        grid = finer->coarsened(gridSize / finer->regionSize().x, this->Parallel);
      }
      else
      {
        RegionGridConfig gc;
        gc.regionSize = glm::ivec3(gridSize);
        gc.apron = config.apron;
        grid = RegionGrid::build(view, gc, this->Parallel);
      }
      it = this->Candidates.emplace(key, EmptySpaceSkipper(this->Parallel)).first;
      it->second.setRegionGrid(std::move(grid));
    }
    // Two candidates can share a grid (4^3 plain and 8^3 tight on the same
    // 4^3 grid): each one's BVH is counted right after its own update.
    ClusteringConfig clustering = config.clustering;
    clustering.blockFactor = tight ? 2 : 1;
    it->second.update(params, clustering);
    if (!endsSet)
    {
      // The first candidate's boxes (the finest, candidates ascending)
      // bound the ray-end march; any candidate's give the same ends.
      computeRayEnds(view, endTable, rays, this->Parallel, &it->second.bvh());
      endsSet = true;
    }
    RegionChoice::Candidate c{ size, tight,
      countRays(it->second.bvh(), rays, config.loop, this->Parallel), 0.0 };
    c.cost = c.counts.samples + config.nodeWeight * c.counts.nodes;
    if (choice.size == 0 || c.cost < best)
    {
      choice.size = size;
      best = c.cost;
    }
    choice.candidates.push_back(c);
  }
  for (const CostRay& r : rays)
  {
    if (r.end >= 0.0f)
    {
      choice.everySample += std::floor(r.end) + 1.0;
    }
  }
  return choice;
}

const RegionGrid* RegionSizeChooser::grid(int gridSize, int apron) const
{
  const EmptySpaceSkipper* s = this->skipper(gridSize, apron);
  return s ? &s->regionGrid() : nullptr;
}

const EmptySpaceSkipper* RegionSizeChooser::skipper(int gridSize, int apron) const
{
  const auto it = this->Candidates.find(std::make_pair(gridSize, apron));
  return it == this->Candidates.end() ? nullptr : &it->second;
}

std::size_t RegionSizeChooser::memoryBytes() const
{
  std::size_t bytes = 0;
  for (const auto& c : this->Candidates)
  {
    bytes += c.second.memoryBytes();
  }
  return bytes;
}

} // namespace bvhv
