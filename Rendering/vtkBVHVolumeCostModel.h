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

#include "vtkDataArray.h"    // vtkSmartPointer<vtkDataArray>
#include "vtkSmartPointer.h" // the array a background choice reads
#include "vtkType.h"         // vtkMTimeType

#include <chrono>
#include <future>
#include <string>
#include <vector>

class vtkBVHVolumeMapper;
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
    double everySample = 0.0; ///< the same rays' samples with skipping off, scaled so
  };

  explicit RegionSizeCost(ParallelFor parallel)
    : Chooser(parallel)
    , Parallel(std::move(parallel))
  {
  }
  /// Waits for a background choice (it reads the chooser and the array).
  ~RegionSizeCost() { this->wait(); }
  RegionSizeCost(const RegionSizeCost&) = delete;
  RegionSizeCost& operator=(const RegionSizeCost&) = delete;

  /// The cost model's region edge for this frame, re-chosen only when its
  /// inputs changed; 0 when it cannot choose (the volume out of view, rays
  /// past kMaxCostSteps: warned once): the caller takes the automatic size.
  /// `params` and `key` are makeActivityParams' for this frame (tables not
  /// filled). When only the opacity changed, and it changed since the frame
  /// before as well, within `editInterval` seconds of the last choice, the
  /// last choice is kept (deferred(): how often); the first frame whose
  /// opacity is the frame before's chooses (CostModelEditInterval).
  /// With `background`, a choice whose only new input since the last one
  /// is the opacity runs on a worker thread (CostModelInBackground): this
  /// frame keeps the last size, and the first call after the worker is
  /// done takes its size (and its stats). Any other change waits for it.
  int choose(vtkBVHVolumeMapper* mapper, vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
    const VolumeView& view, vtkDataArray* scalars, const ActivityParams& params,
    const std::string& key, double sampleDistance, bool softwareGL, double editInterval,
    bool background);
  /// RegionSizeByCost off: drops the candidates and the last choice.
  void clear();
  /// Blocks until no background choice runs (its result waits for choose()).
  void wait() const;
  const Stats& stats() const { return this->Last; }
  /// Frames that kept the last choice although the opacity had changed.
  long long deferred() const { return this->Deferred; }
  /// Choices made (a background one counted when it starts), and of them,
  /// those in the background.
  long long choices() const { return this->Choices; }
  long long backgroundChoices() const { return this->BackgroundChoices; }
  /// The candidates' grid of edge `gridSize` and `apron` when it was built
  /// from `scalars` as they are now, else null. Waits for a background
  /// choice (the grids are the worker's while it runs).
  const RegionGrid* grid(vtkDataArray* scalars, int gridSize, int apron) const;
  /// The candidates' skipper of edge `gridSize` and `apron` when the last
  /// choice taken was made for the opacity `key` (makeActivityParams') and
  /// `scalars` as they are now, and no background choice has run since:
  /// its bits, boxes and BVH are what the renderer's update would compute
  /// on that grid (EmptySpaceSkipper::adopt checks the clustering). Else null.
  const EmptySpaceSkipper* chosenState(
    vtkDataArray* scalars, const std::string& key, int gridSize, int apron) const;
  /// The candidates' bytes; while a background choice runs, those of the
  /// last choice taken.
  std::size_t memoryBytes() const
  {
    return this->Pending.valid() ? this->Bytes : this->Chooser.memoryBytes();
  }

private:
  /// What a background choice hands back.
  struct Result
  {
    RegionChoice choice;
    std::string key, step, rest;
    double perRay = 1.0;
    double ms = 0.0; // set-up on the frame plus the worker's time
    std::size_t bytes = 0;
    std::chrono::steady_clock::time_point done;
  };

  /// choose()'s rule for a TF drag: true to keep the last choice this frame.
  bool KeepDuringDrag(
    const std::string& full, const std::string& rest, vtkDataArray* scalars, double editInterval);
  /// Waits for the background choice and takes its size, key and stats.
  void Take();
  /// The last choice's size, keys and stats from the chooser's `choice`.
  void Apply(const RegionChoice& choice, const std::string& full, const std::string& step,
    const std::string& rest, double perRay, double ms, std::chrono::steady_clock::time_point done);

  RegionSizeChooser Chooser;
  ParallelFor Parallel;
  std::string Key;
  std::string StepKey;    ///< Key's sample-distance part
  std::string RestKey;    ///< Key without the opacity and step parts
  std::string PendingKey; ///< the last frame's key, when it kept the choice
  std::chrono::steady_clock::time_point ChoiceClock;
  long long Deferred = 0;
  vtkDataArray* Data = nullptr;
  vtkMTimeType DataTime = 0;
  int Chosen = 0;
  bool WarnedLong = false;
  Stats Last;
  long long Choices = 0;
  long long BackgroundChoices = 0;
  std::size_t Bytes = 0;                ///< memoryBytes() while the worker runs
  std::string PendingRest;              ///< the worker's settings key
  vtkSmartPointer<vtkDataArray> Reading; ///< the array the worker reads, kept alive
  /// The background choice (last member: destroyed, so waited for, first).
  std::future<Result> Pending;
};

} // namespace rendering
} // namespace bvhv

#endif
