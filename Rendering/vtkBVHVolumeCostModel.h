// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeCostModel.h
 * @brief The region-size cost model's inputs from VTK (internal): the rays of
 * the current view and the opacity the renderer reads.
 *
 * Module/SkipCost.h counts, per candidate region size, the samples and BVH
 * node visits of the shader's skipping loop on a coarse grid of the view's
 * rays; this file makes those rays (through the renderer's display-to-world
 * transform, the volume's matrix and the image's index transform, so any
 * camera, prop matrix, spacing and direction matrix is covered) and the
 * per-sample opacity table that decides where a composite ray terminates.
 */
#ifndef vtkBVHVolumeCostModel_h
#define vtkBVHVolumeCostModel_h

#include "Activity.h"
#include "SkipCost.h"

#include "vtkType.h" // vtkMTimeType

#include <chrono>
#include <string>
#include <vector>

class vtkBVHVolumeMapper;
class vtkDataArray;
class vtkImageData;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;

namespace bvhv
{
namespace rendering
{

/// CostModelNodeWeight's per-renderer defaults (samples per BVH node visit):
/// fitted on an NVIDIA H100 at 1024^2 (gpu-opt-notes-2026-12-21.md; the
/// lean walk's refit, 1.43, picks sizes of equal time) and on llvmpipe at
/// 384^2 (gpu-opt-notes-2026-12-18.md), five real volumes each.
constexpr double kNodeWeightHardwareGL = 3.48;
constexpr double kNodeWeightSoftwareGL = 1.24;

/// `n` x `n` rays over the renderer's viewport in voxel index space of
/// `input` (whose voxel grid has `dims` points), one sample of
/// `sampleDistance` (the volume's local units) per unit t, each starting
/// where it enters the voxel box; rays that miss the box are left out.
std::vector<CostRay> costRays(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
  glm::ivec3 dims, double sampleDistance, int n);

/// The opacity per sample the renderer reads for component `transfer` of
/// `params` (over the range makeActivityParams gave it): the scalar opacity
/// function sampled like VTK's table, corrected for the sample distance
/// (1 - (1 - a)^(sampleDistance / ScalarOpacityUnitDistance)). Gradient
/// opacity is left out: an estimate of where rays terminate, not a render.
OpacityTable shownOpacity(
  vtkVolumeProperty* property, const ActivityParams& params, int transfer, double sampleDistance);

/// The shader's skipping loop for this frame as the mapper configures it:
/// IntervalsPerQuery, the merge gap in steps (IntervalMergeGap, default 1,
/// plus the pad on both sides), the pad (isosurface: one step per
/// isovalue), in-loop requery (InLoopRequery; automatic = off on software GL).
SkipLoopConfig skipLoopConfig(
  vtkBVHVolumeMapper* mapper, const ActivityParams& params, bool softwareGL);

/// The mapper's RegionSizeByCost: the chooser and what its last choice was
/// made for (the opacity key, the data, the mapper's clustering and loop
/// settings; not the camera, so moving it does not re-choose).
class RegionSizeCost
{
public:
  /// Rays per side of the grid over the viewport (64^2 = 4096 rays).
  static constexpr int kRays = 64;

  struct Stats
  {
    double ms = 0.0;      ///< the last choice, all candidates
    double samples = 0.0; ///< the chosen size's counts, scaled to the viewport's pixels
    double nodes = 0.0;
  };

  explicit RegionSizeCost(ParallelFor parallel)
    : Chooser(parallel)
    , Parallel(std::move(parallel))
  {
  }
  /// The cost model's region edge for this frame, re-chosen only when its
  /// inputs changed; 0 when it cannot choose (the volume out of view, rays
  /// past kMaxCostSteps: warned once): the caller takes the automatic size.
  /// `params` and `key` are makeActivityParams' for this frame (tables not
  /// filled). When only the opacity changed, and it changed since the frame
  /// before as well, within `editInterval` seconds of the last choice, the
  /// last choice is kept (deferred(): how often); the first frame whose
  /// opacity is the frame before's chooses (CostModelEditInterval).
  int choose(vtkBVHVolumeMapper* mapper, vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
    const VolumeView& view, vtkDataArray* scalars, const ActivityParams& params,
    const std::string& key, double sampleDistance, bool softwareGL, double editInterval);
  /// RegionSizeByCost off: drops the candidates and the last choice.
  void clear();
  const Stats& stats() const { return this->Last; }
  /// Frames that kept the last choice although the opacity had changed.
  long long deferred() const { return this->Deferred; }
  /// The candidates' grid of edge `gridSize` and `apron` when it was built
  /// from `scalars` as they are now, else null.
  const RegionGrid* grid(vtkDataArray* scalars, int gridSize, int apron) const;
  std::size_t memoryBytes() const { return this->Chooser.memoryBytes(); }

private:
  /// choose()'s rule for a TF drag: true to keep the last choice this frame.
  bool KeepDuringDrag(
    const std::string& full, const std::string& rest, vtkDataArray* scalars, double editInterval);

  RegionSizeChooser Chooser;
  ParallelFor Parallel;
  std::string Key;
  std::string RestKey;    ///< Key without the opacity part
  std::string PendingKey; ///< the last frame's key, when it kept the choice
  std::chrono::steady_clock::time_point ChoiceClock;
  long long Deferred = 0;
  vtkDataArray* Data = nullptr;
  vtkMTimeType DataTime = 0;
  int Chosen = 0;
  bool WarnedLong = false;
  Stats Last;
};

} // namespace rendering
} // namespace bvhv

#endif
