// SPDX-License-Identifier: BSD-3-Clause
/// @file SkipCost.h
/// @brief What skipping costs a ray, counted on the CPU: the samples, BVH
/// node visits and intervals the ray-cast shader's skipping loop takes.
///
/// The frame time of a skipping ray caster is, to first order, a cost per
/// sample plus a cost per BVH node visited (issue 7's notes fit
/// 11.1 ms per M samples + 13.8 ms per M nodes on llvmpipe at 384^2). Both
/// counts depend on the region size, and the best size differs per volume
/// and transfer function. This file counts them without rendering, so a
/// region size can be chosen by a cost model:
///
/// - `rayEnd`: where the ray stops: the first step at which front-to-back
///   compositing of the opacity table passes the termination threshold
///   (nearest-voxel lookups: an estimate; the GPU interpolates), else its last
///   step. Samples that skipping drops read zero opacity, so this end is the
///   same for every region size and for the stock ray.
/// - `walkLikeTheShader`: the skipping loop of vtkBVHVolumeNextFS.glsl /
///   StepFS / DecFS on the CPU reference walk (`firstLeaves`, the same K, merge
///   gap and pad), counting what the shader's diagnostic modes count
///   (DIAGNOSTIC_SAMPLES, DIAGNOSTIC_BVH_NODES, DIAGNOSTIC_INTERVALS).
///
/// Rays are in voxel index space with one step as the direction: t counts
/// steps from the ray's first sample.
#pragma once

#include "EmptySpaceSkipper.h"
#include "OpacityTable.h"
#include "Parallel.h"
#include "RayTraversal.h"
#include "VolumeView.h"

#include <map>
#include <utility>
#include <vector>

namespace bvhv
{

/// The ray caster's settings the counts depend on.
struct SkipLoopConfig
{
  int k = 16;             ///< leaves collected per query (IntervalsPerQuery)
  float mergeGap = 1.0f;  ///< intervals closer than this many steps are merged
  float padSteps = 0.0f;  ///< steps kept on each side of an interval (isosurface)
  /// Collect more leaves when the list runs out (hardware GL); false takes
  /// every remaining sample instead (the default on software GL).
  bool inLoopRequery = true;
};

struct SkipCounts
{
  double samples = 0.0;
  double nodes = 0.0;
  double intervals = 0.0;
  double queries = 0.0;
  SkipCounts& operator+=(const SkipCounts& o)
  {
    samples += o.samples;
    nodes += o.nodes;
    intervals += o.intervals;
    queries += o.queries;
    return *this;
  }
};

/// Longest ray the counts follow, in steps (2^16: a 2048^3 diagonal at
/// 0.5-voxel steps is 7,100). Both functions below clamp `lastStep` to it,
/// so a degenerate sample distance cannot make them loop for ever; callers
/// should not ask for longer rays (the mapper falls back to the automatic
/// region size).
constexpr float kMaxCostSteps = 65536.0f;

/// The opacity front-to-back compositing stops at (VTK's GPU mapper:
/// 1 - 1/255).
constexpr float kTerminationOpacity = 1.0f - 1.0f / 255.0f;

/// The last step index the stock ray takes: the first step at which the
/// composited opacity exceeds kTerminationOpacity, else `lastStep`. `table`
/// holds the per-sample opacity (already corrected for the sample distance)
/// read at component 0 of `volume`, nearest voxel. With `skip` (a BVH over
/// the boxes of an activity computed from the same opacity function, any
/// region size) only the steps inside its boxes are read: a step outside
/// every box lies in inactive regions, whose ranges with their aprons read
/// zero opacity at the nearest voxel too, so the end is the same as the full
/// march's (tested on the real volumes), at a fraction of the reads.
float rayEnd(const VolumeView& volume, const OpacityTable& table, const Ray& ray, float lastStep,
  const LinearBvh* skip = nullptr);

/// The counts of the shader's skipping loop on `ray`, whose last step in the
/// volume is `lastStep` and which stops after step `end` (rayEnd): jumps to
/// each interval's first step, samples to its last, queries again when the
/// list runs out (or, without in-loop requery, samples to the end). Queries
/// reach to `lastStep`, as the shader's do: it cannot know where the ray
/// will terminate.
SkipCounts walkLikeTheShader(const LinearBvh& bvh, const Ray& ray, float lastStep, float end,
  const SkipLoopConfig& config);

/// A ray of the cost model: voxel index space, one step as direction, its
/// last step in the volume and the step it stops after (rayEnd).
struct CostRay
{
  Ray ray;
  float last = 0.0f;
  float end = 0.0f;
};

/// Sets every ray's `end` by rayEnd (table: the renderer's per-sample
/// opacity of component 0), or to its `last` when `table` is null (blend
/// modes without early termination); `skip` as for rayEnd.
void computeRayEnds(const VolumeView& volume, const OpacityTable* table, std::vector<CostRay>& rays,
  const ParallelFor& parallel = threadParallelFor(), const LinearBvh* skip = nullptr);

/// Sums walkLikeTheShader over `rays` (the rays run by `parallel`; the sum
/// is over whole numbers, so it does not depend on the threads).
SkipCounts countRays(const LinearBvh& bvh, const std::vector<CostRay>& rays,
  const SkipLoopConfig& config, const ParallelFor& parallel = serialFor());

/// What the region-size cost model weighs.
struct RegionChoiceConfig
{
  /// Region edges tried (those whose grid would pass kTightRegionLimit regions are left out).
  std::vector<int> candidates = { 4, 8, 16, 32 };
  /// Cost of one BVH node visit in samples: frame time ~ samples + nodeWeight
  /// * nodes. 1.24 = 13.8 / 11.1 ms per M, fitted on llvmpipe (384^2, five
  /// real volumes, gpu-opt-notes-2026-12-18.md); the mapper gives 3.48 on
  /// hardware GL (fitted on an NVIDIA H100, gpu-opt-notes-2026-12-21.md).
  double nodeWeight = 1.24;
  bool tightBoxes = true; ///< as the mapper's TightBoxes (tightBoxesApply decides per size)
  int apron = 1;          ///< RegionGridConfig::apron
  ClusteringConfig clustering; ///< blockFactor is set per candidate
  SkipLoopConfig loop;
};

struct RegionChoice
{
  int size = 0; ///< 0 when no candidate applies
  /// Each candidate's counts and modelled cost (samples + nodeWeight * nodes).
  struct Candidate
  {
    int size;
    bool tight;
    SkipCounts counts;
    double cost;
  };
  std::vector<Candidate> candidates;
  /// The samples of the same rays with skipping off (every step up to each
  /// ray's end): what the stock loop takes, for the comparison with `cost`.
  double everySample = 0.0;
};

/// The region size by the cost model: keeps a skipper per candidate size
/// (its grid per volume: the first from the voxels, the larger ones
/// coarsened from a held grid; its activity, clusters and BVH per TF) and counts
/// each one's skipping loop on the cost rays.
class RegionSizeChooser
{
public:
  explicit RegionSizeChooser(ParallelFor parallel = threadParallelFor());
  /// Per volume: drops the candidates' grids (the next choose() rebuilds them).
  void reset();
  /// Per TF or view: the cheapest candidate for `rays`. With `endTable`
  /// (the per-sample opacity, as for rayEnd) it first sets the rays' ends,
  /// marching only inside the boxes of the finest candidate; without, the
  /// ends must be set. `params` must carry filled tables (as
  /// EmptySpaceSkipper::update needs) of the opacity `endTable` was made from.
  RegionChoice choose(const VolumeView& view, const ActivityParams& params,
    std::vector<CostRay>& rays, const RegionChoiceConfig& config,
    const OpacityTable* endTable = nullptr);
  /// The candidate grid of region edge `gridSize` and `apron` (as built by
  /// the last choose() calls since reset()), or null: the renderer's skipper
  /// takes the chosen size's grid from here instead of building it again.
  const RegionGrid* grid(int gridSize, int apron) const;
  /// That candidate's skipper (its bits, boxes and BVH from the last
  /// choose() that reached it), or null.
  const EmptySpaceSkipper* skipper(int gridSize, int apron) const;
  /// Bytes held by the candidates' grids, bits, boxes and nodes.
  std::size_t memoryBytes() const;

private:
  ParallelFor Parallel;
  /// Keyed by (grid region edge, apron).
  std::map<std::pair<int, int>, EmptySpaceSkipper> Candidates;
};

} // namespace bvhv
