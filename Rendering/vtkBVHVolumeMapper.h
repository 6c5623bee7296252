// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkBVHVolumeMapper
 * @brief VTK's GPU ray caster with lossless region-clustered BVH empty-space skipping.
 *
 * A drop-in replacement for vtkOpenGLGPUVolumeRayCastMapper (same inputs,
 * same vtkVolumeProperty, same image). Per volume it keeps the min/max of
 * every region of the input scalars; on every transfer-function edit it marks
 * the regions that can contribute under the current blend mode, clusters them
 * into boxes (re-clustering only when the marks changed), builds a BVH over
 * the boxes and uploads it as an RGBA32UI texture. The stock shader is
 * extended through VTK's own render-pass hook (vtkOpenGLRenderPass in the
 * volume's property keys, never the user's vtkShaderProperty): at ray start
 * and whenever the ray leaves a box, it asks the BVH for the next box and
 * jumps a whole number of steps, so every sample it takes is one the stock
 * mapper takes; with no box left the ray ends.
 *
 * Skipping is left out (the shader has no skipping code) when it is off, when
 * it cannot pay (more than MaxActiveFraction of the regions active, or the
 * cost model's walk costs more than the samples it saves), and on
 * paths it does not cover: partitioned textures, label-map masks, 2D transfer
 * functions, slice blending, scalar types other than 8/16/32-bit ints, float
 * and double, and more than 4 components; on a vtkRectilinearGrid, cell
 * scalars and coordinates that do not strictly increase. Those render exactly
 * as the stock mapper does and warn once; SkippingActive and SkippingStatus
 * say why. A vtkRectilinearGrid is skipped over in its own coordinates, with
 * VTK's per-sample coordinate lookup done as a binary search
 * (vtkBVHVolumeRectilinear.h).
 *
 * One mapper may draw several vtkVolumes (each with its own property): it
 * keeps each volume's marks, boxes, BVH and node texture, dropped once the
 * volume is deleted, and one 3D texture of the input for all of them.
 *
 * Statistics (read-only) describe the last render.
 */
#ifndef vtkBVHVolumeMapper_h
#define vtkBVHVolumeMapper_h

#include "vtkBVHVolumeRenderingModule.h" // for export macro
#include "vtkOpenGLGPUVolumeRayCastMapper.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class vtkBVHVolumeShaderPass;
class vtkDataArray;
class vtkImageData;
class vtkShaderProgram;
namespace bvhv
{
struct ActivityParams; // Module/Activity.h
struct VolumeView;     // Module/VolumeView.h
}

class VTKBVHVOLUMERENDERING_EXPORT vtkBVHVolumeMapper : public vtkOpenGLGPUVolumeRayCastMapper
{
public:
  static vtkBVHVolumeMapper* New();
  vtkTypeMacro(vtkBVHVolumeMapper, vtkOpenGLGPUVolumeRayCastMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ClusteringMethods
  {
    SAT_CUBES = 0,   ///< the paper's: fully active cubes from a 3D summed-area table
    GREEDY_BOXES = 1 ///< ours: greedy non-cubic boxes (fewer, built faster)
  };

  enum ThreadingModes
  {
    THREADING_AUTO = 0,   ///< vtkSMPTools unless its backend is Sequential; then own std::threads
    THREADING_VTK_SMP = 1 ///< always vtkSMPTools, whatever its backend (Sequential: one thread)
  };

  enum DiagnosticModes
  {
    DIAGNOSTIC_OFF = 0,
    DIAGNOSTIC_BVH_NODES = 1, ///< per-pixel BVH nodes visited, as a heat ramp
    DIAGNOSTIC_SAMPLES = 2,   ///< per-pixel samples taken, as a heat ramp
    DIAGNOSTIC_USEFUL_SAMPLES = 3, ///< samples that read a positive opacity (composite)
    DIAGNOSTIC_MISSED_SAMPLES = 4, ///< verification: positive-opacity samples skipping would drop
    DIAGNOSTIC_WALK_ONLY = 5, ///< cost probe: every ray walks the BVH, then takes every sample
    DIAGNOSTIC_NEEDED_NODES = 6, ///< BVH nodes one query over only the marched part of the ray visits
    DIAGNOSTIC_INTERVALS = 7, ///< intervals entered (each a jump and a re-entry into the sample loop)
    DIAGNOSTIC_JUMP_ADDITIONS = 8, ///< float additions the jumps made one by one
    DIAGNOSTIC_JUMP_RUNS = 9 ///< binade runs the jumps took (one integer addition per axis each)
  };

  ///@{
  /// Empty-space skipping on (default) or off. Off renders exactly the stock
  /// mapper's shader.
  vtkSetMacro(EmptySpaceSkipping, bool);
  vtkGetMacro(EmptySpaceSkipping, bool);
  vtkBooleanMacro(EmptySpaceSkipping, bool);
  ///@}

  ///@{
  /// Voxels per region edge, 1..1024; 0 (default) picks the smallest of
  /// 8, 16, 32, 64, 128 that keeps the grid at or below 2^18 regions, or,
  /// with RegionSizeByCost, the cheapest size by the cost model.
  vtkSetClampMacro(RegionSize, int, 0, 1024);
  vtkGetMacro(RegionSize, int);
  ///@}

  ///@{
  /// Cost model for the region size (applies when RegionSize is 0). On
  /// every transfer-function or data change (during a TF drag at most once
  /// per CostModelEditInterval), each of the region edges 4, 8,
  /// 16, 32 (those whose grid stays within 2^21 regions) gets its own
  /// activity, clusters and BVH, and the samples and BVH node visits of the
  /// shader's skipping loop are counted on the CPU (Module/SkipCost.h) for
  /// 64 x 64 rays of the current view, composite rays stopping where the
  /// opacity saturates. The size with the least samples +
  /// CostModelNodeWeight x nodes is rendered. The image is the same for
  /// every size (lossless); only time differs. It costs host memory (a grid
  /// per candidate, in HostMemoryBytes) and time per TF edit
  /// (LastRegionChoiceTime). Camera moves alone do not re-choose.
  /// 1 on, 0 off, -1 (default) on for hardware GL and off on
  /// llvmpipe/softpipe/SWR: on NVIDIA H200s it was 1.5-2% faster than the
  /// automatic size over four sparse volumes in three runs (all of it from
  /// one volume, 8% faster at 4^3), at 1-4 ms more per TF edit; on
  /// llvmpipe its choice costs more than the frames it saves on interaction.
  vtkSetClampMacro(RegionSizeByCost, int, -1, 1);
  vtkGetMacro(RegionSizeByCost, int);
  void RegionSizeByCostOn() { this->SetRegionSizeByCost(1); }
  void RegionSizeByCostOff() { this->SetRegionSizeByCost(0); }
  /// Cost of one BVH node visit in samples, 0..1000, or negative (default
  /// -1) for the weight fitted for the renderer's class of GL: 3.48
  /// on hardware GL (fitted on an NVIDIA H100, 2026-12-21, with the walk of
  /// then; a refit on an H200 with the lean walk of 2026-12-22 gave 1.43,
  /// which picks 4^3 on two more volumes for equal time over 1024^2 and
  /// 2048^2 windows, so 3.48 stayed) and 1.24 on software GL (fitted on
  /// llvmpipe, five real volumes, issue 7's notes).
  vtkSetClampMacro(CostModelNodeWeight, double, -1.0, 1000.0);
  vtkGetMacro(CostModelNodeWeight, double);
  /// While the opacity changes from one frame to the next (a transfer
  /// function being dragged), the cost model chooses again at most once per
  /// this many seconds and keeps its last size in between; the first frame
  /// whose opacity is the frame before's chooses at once. The image is the
  /// same for any size; what it saves is the choice on most drag frames
  /// (5-12 ms a frame on real volumes at 1024^2 on an NVIDIA H100, 27 ms at
  /// 2048^3; gpu-opt-notes-2026-12-22.md). 0: choose on every edit (the
  /// behaviour before 2026-12-22). Default 0.5; 0..3600.
  vtkSetClampMacro(CostModelEditInterval, double, 0.0, 3600.0);
  vtkGetMacro(CostModelEditInterval, double);
  /// A choice whose only new input since the last choice is the opacity
  /// (a TF edit; the data, the view's settings and the mapper's the same)
  /// runs on a worker thread when on (default): the frame of the edit
  /// renders with the last size, and the first frame after the worker is
  /// done takes its size (its image is the same; a changed size rebuilds
  /// the clusters on that frame). A single edit then no longer pays the
  /// choice on its frame (2.9-8 ms at 1024^2 on real volumes on an NVIDIA
  /// H100, 27 ms at 2048^3). The worker reads the voxels (the rays' ends)
  /// and holds a reference to the scalar array until it is done; a data
  /// or settings change, RegionSizeByCost off, SetThreading and the
  /// mapper's deletion wait for it. Off: every choice runs on its frame.
  vtkSetMacro(CostModelInBackground, bool);
  vtkGetMacro(CostModelInBackground, bool);
  vtkBooleanMacro(CostModelInBackground, bool);
  /// Blocks until no background choice runs; the next render takes its size.
  void WaitForRegionChoice();
  /// The cost model's choices since the mapper was made (one in the
  /// background counted when it starts), and of them those in the background.
  vtkIdType GetRegionChoices();
  vtkIdType GetRegionChoicesInBackground();
  /// Frames that kept the cost model's last size although the opacity had
  /// changed (CostModelEditInterval, or a background choice still running),
  /// since the mapper was made.
  vtkIdType GetRegionChoicesDeferred();
  /// Milliseconds of the last choice (all candidates' passes and counts).
  vtkGetMacro(LastRegionChoiceTime, double);
  /// The cost model's counts for the size it chose, scaled from its rays to
  /// the viewport's pixels: samples and BVH node visits of one frame of the
  /// view it was made for (what DIAGNOSTIC_SAMPLES / DIAGNOSTIC_BVH_NODES
  /// count exactly); 0 before the first choice. EstimatedSamplesWithoutSkipping:
  /// the same rays' samples with skipping off (every step to the ray's end).
  vtkGetMacro(EstimatedSamples, double);
  vtkGetMacro(EstimatedNodeVisits, double);
  vtkGetMacro(EstimatedSamplesWithoutSkipping, double);
  ///@}

  ///@{
  /// How active regions become boxes (default GREEDY_BOXES).
  vtkSetClampMacro(ClusteringMethod, int, SAT_CUBES, GREEDY_BOXES);
  vtkGetMacro(ClusteringMethod, int);
  void SetClusteringMethodToSatCubes() { this->SetClusteringMethod(SAT_CUBES); }
  void SetClusteringMethodToGreedyBoxes() { this->SetClusteringMethod(GREEDY_BOXES); }
  ///@}

  ///@{
  /// GREEDY_BOXES only: the largest fraction of inactive regions a box may
  /// hold, in [0, 0.9] (default 0: boxes are fully active). Any value keeps
  /// the image; larger values trade empty samples for fewer boxes.
  vtkSetClampMacro(MaxEmptyFraction, double, 0.0, 0.9);
  vtkGetMacro(MaxEmptyFraction, double);
  ///@}

  ///@{
  /// Tight boxes (default on): activity is tested per region of half the
  /// region edge, the boxes are still made of whole regions (a region is
  /// active when one of its 8 halves is), and each box then shrinks to the
  /// bounds of its active halves: about as many boxes, fewer samples. Applies
  /// when the region edge is even and at least 4 and the half-edge grid has at
  /// most 2^21 regions; TightBoxesActive says whether the last render applied
  /// it. The region statistics below then count half-edge regions.
  vtkSetMacro(TightBoxes, bool);
  vtkGetMacro(TightBoxes, bool);
  vtkBooleanMacro(TightBoxes, bool);
  vtkGetMacro(TightBoxesActive, bool);
  ///@}

  ///@{
  /// Skipping turns itself off for a transfer function that leaves more than
  /// this fraction of the regions active (default 0.9), and, where the cost
  /// model chose the region size (RegionSizeByCost), where its samples plus
  /// node visits exceed 0.9 of its samples without skipping (coarse steps
  /// over a dense volume: VTK's auto-adjusted steps while the camera moves).
  /// 1 keeps skipping on wherever it applies (neither rule acts).
  vtkSetClampMacro(MaxActiveFraction, double, 0.0, 1.0);
  vtkGetMacro(MaxActiveFraction, double);
  ///@}

  ///@{
  /// What runs the CPU passes (region grid, activity, clustering, BVH, the
  /// cost model's counts). THREADING_AUTO (default): vtkSMPTools when its
  /// backend is a parallel one (STDThread, TBB, OpenMP, with its thread
  /// count); when it is Sequential, the default of VTK's own builds
  /// (Debian's VTK, ParaView's, the Python wheels), a std::thread loop over
  /// the hardware's threads, so a TF edit does not rebuild on one core.
  /// THREADING_VTK_SMP: always vtkSMPTools (Sequential: one thread). The
  /// backend is looked up at every pass; the results are the same either
  /// way. ThreadingDescription says what runs them now. Several MPI ranks
  /// on one host (pvserver) each use all its hardware threads in AUTO, as
  /// vtkSMPTools' STDThread backend does; THREADING_VTK_SMP with a
  /// Sequential backend keeps each rank on one.
  /// (Waits for a background choice of the cost model, which runs on it.)
  void SetThreading(int mode);
  vtkGetMacro(Threading, int);
  void SetThreadingToAuto() { this->SetThreading(THREADING_AUTO); }
  void SetThreadingToVTKSMP() { this->SetThreading(THREADING_VTK_SMP); }
  const char* GetThreadingDescription();
  ///@}

  ///@{
  /// Diagnostic image instead of the rendering: BVH nodes visited, samples
  /// taken, or samples that read a positive opacity (composite only), per
  /// pixel, black (0) to white (DiagnosticScale). DIAGNOSTIC_MISSED_SAMPLES
  /// verifies the frame on the GPU at hand: every sample is taken, and the
  /// count is of positive-opacity samples that skipping would have dropped
  /// (composite only; an all-black image means lossless). With EmptySpaceSkipping off
  /// the image shows the stock ray caster's samples (every sample taken).
  /// DiagnosticCounts writes the exact count as a 24-bit integer in RGB
  /// (R = lowest byte) instead of the ramp, for benchmarks.
  /// DIAGNOSTIC_WALK_ONLY renders the normal image (that of skipping off) but
  /// every ray still runs its BVH walks: its frame time minus skipping off's
  /// is what the walks cost (a benchmark probe). DIAGNOSTIC_NEEDED_NODES
  /// counts the nodes a single walk over only the part of the ray that was
  /// marched (to early termination or the last interval) visits: against
  /// DIAGNOSTIC_BVH_NODES, what walking the whole ray up front costs.
  /// DIAGNOSTIC_INTERVALS counts the intervals each ray entered.
  /// DIAGNOSTIC_JUMP_ADDITIONS and DIAGNOSTIC_JUMP_RUNS count what the ray's
  /// jumps to its intervals cost in the jump coding in use
  /// (GetJumpCodingActive): the float additions made one by one (all the
  /// steps jumped, on the coding that makes every addition) and the binade
  /// runs taken; both 0 without ExactSamplePositions (one multiply-add).
  vtkSetClampMacro(DiagnosticMode, int, DIAGNOSTIC_OFF, DIAGNOSTIC_JUMP_RUNS);
  vtkGetMacro(DiagnosticMode, int);
  vtkSetClampMacro(DiagnosticScale, double, 1.0, 1.0e9);
  vtkGetMacro(DiagnosticScale, double);
  vtkSetMacro(DiagnosticCounts, bool);
  vtkGetMacro(DiagnosticCounts, bool);
  vtkBooleanMacro(DiagnosticCounts, bool);
  ///@}

  ///@{
  /// A ray collects its first 16 intervals before its sample loop. When they
  /// run out: 1 collects more inside the loop, 0 takes every remaining sample
  /// (cheaper on software GL, where loop code costs on every step whether it
  /// runs or not), -1 (default) picks 0 on llvmpipe/softpipe/SWR, else 1.
  /// All three give the same image.
  vtkSetClampMacro(InLoopRequery, int, -1, 1);
  vtkGetMacro(InLoopRequery, int);
  /// On (default): a jump lands bit-for-bit where the stock ray's float
  /// additions land, so every sample is a stock sample (measured: identical
  /// images on llvmpipe and on an NVIDIA H100). On software GL jumps of 32+
  /// steps take the additions in whole-binade runs, one integer addition on
  /// the position's bits per run (Module/ExactSteps.h; needs
  /// GL_ARB_shader_bit_encoding, else every addition is made); on hardware
  /// GL a jump of 32+ steps takes one such run and the rest by additions
  /// (since 2026-12-24; every addition before, which an H100 ran faster
  /// than the runs: issue 7's notes). Off: one multiply-add per jump, images
  /// equal up to float rounding of the sample positions.
  vtkSetMacro(ExactSamplePositions, bool);
  vtkGetMacro(ExactSamplePositions, bool);
  vtkBooleanMacro(ExactSamplePositions, bool);
  /// Box intervals a ray collects per BVH walk (1..32, default 16).
  vtkSetClampMacro(IntervalsPerQuery, int, 1, 32);
  vtkGetMacro(IntervalsPerQuery, int);
  /// Intervals of a ray closer than this many sample steps are merged into
  /// one (the samples in the gap are taken: inactive space, no change to the
  /// image); fewer jumps against more samples. Negative (default) = 1 step
  /// (plus the isosurface padding), the smallest gap worth a jump.
  vtkSetClampMacro(IntervalMergeGap, double, -1.0, 1.0e6);
  vtkGetMacro(IntervalMergeGap, double);
  ///@}

  ///@{
  /// Distributed rendering (e.g. ParaView with IceT): the extent of the whole
  /// volume that this mapper's input is a piece of (point indices, same
  /// origin and spacing). When set and different from the input's extent,
  /// every ray takes the samples the whole volume's ray takes (first sample
  /// at the whole volume's entry plus the jitter, then whole steps), and only
  /// those in its piece, half-open [entry, exit) along the ray on the faces
  /// shared with other pieces, so the pieces' samples together are those of
  /// one mapper rendering the whole volume, each taken once; with
  /// LockSampleDistanceToInputSpacing the sample distance is derived from
  /// the whole extent. Default empty (0, -1, 0, -1, 0, -1): off, and off
  /// whenever the input is the whole volume (the stock shader). Works with
  /// skipping on and off. Not applied (the stock piece rays, with a warning)
  /// with clipping planes, partitioned textures, several inputs or a
  /// non-identity direction matrix; WholeVolumeLatticeActive says whether the
  /// last render applied it. See vtkBVHVolumeLatticeFS.glsl.
  vtkSetVector6Macro(WholeVolumeExtent, int);
  vtkGetVector6Macro(WholeVolumeExtent, int);
  vtkGetMacro(WholeVolumeLatticeActive, bool);
  ///@}

  ///@{
  /// Statistics of the last render.
  /// Whether the last render skipped empty space, and why not when it did not.
  vtkGetMacro(SkippingActive, bool);
  const char* GetSkippingStatus() const { return this->SkippingStatus.c_str(); }
  /// Region edge used (after the automatic choice), regions, active regions.
  vtkGetVector3Macro(EffectiveRegionSize, int);
  vtkGetMacro(NumberOfRegions, vtkIdType);
  vtkGetMacro(NumberOfActiveRegions, vtkIdType);
  vtkGetMacro(NumberOfClusters, vtkIdType);
  vtkGetMacro(NumberOfBVHNodes, vtkIdType);
  /// Milliseconds of the last pass of each kind.
  vtkGetMacro(LastRegionGridTime, double);
  vtkGetMacro(LastActivityTime, double);
  vtkGetMacro(LastClusteringTime, double);
  vtkGetMacro(LastBVHBuildTime, double);
  vtkGetMacro(LastUploadTime, double);
  /// How many times each pass ran since the mapper was created. A grid
  /// RegionSizeByCost already built for the chosen size is copied, not
  /// built again, and not counted.
  vtkGetMacro(RegionGridBuilds, vtkIdType);
  vtkGetMacro(ActivityPasses, vtkIdType);
  vtkGetMacro(ClusteringPasses, vtkIdType);
  vtkGetMacro(BVHBuilds, vtkIdType);
  vtkGetMacro(BVHUploads, vtkIdType);
  /// Per-TF states (activity bits, boxes, BVH) copied from RegionSizeByCost's
  /// candidate instead of computed: the frame whose choice (or whose taken
  /// background choice) was made for its TF, at a size the cost model
  /// tried. Not counted in the three passes above; the Last*Time of those
  /// passes read 0 on such a frame (LastRegionChoiceTime holds their cost).
  vtkGetMacro(ClustersFromCostModel, vtkIdType);
  /// Host bytes held for skipping (grid, and every drawn volume's bits,
  /// boxes, nodes), and GPU bytes of the node textures (one per volume and
  /// GL context).
  vtkGetMacro(HostMemoryBytes, vtkIdType);
  vtkGetMacro(GPUMemoryBytes, vtkIdType);
  /// The node texture's layout the last render used: 1 (default) = one
  /// RGBA32UI texel per node (16-bit bounds); 0 = two texels per node, used
  /// when a bound is past 65535; 2 = one texel, and the walk also fetches a
  /// node's successors before testing it; 3 = two texels of float bounds
  /// widened on the CPU. The benchmark probe BVHV_NODE_LAYOUT (0-3)
  /// overrides the default. Same samples, same image.
  vtkGetMacro(NodeLayoutActive, int);
  /// How the last render's exact jumps were coded: 3 (default on software GL
  /// with GL_ARB_shader_bit_encoding) = jumps of 32+ steps in whole-binade
  /// runs (Module/ExactSteps.h); 4 (default on hardware GL with that
  /// extension, since 2026-12-24) = a jump of 32+ steps takes one such run,
  /// the steps left one float addition each; 0 = one float addition per
  /// step skipped (without the extension; also reported when skipping or
  /// ExactSamplePositions is off); 1, 2 = benchmark probes (BVHV_JUMP_MODE).
  /// Same samples, same image.
  vtkGetMacro(JumpCodingActive, int);
  ///@}

  void ReleaseGraphicsResources(vtkWindow* window) override;

  /// Refuses inputs of a type the ray caster cannot render with a VTK error
  /// (vtkGPUVolumeRayCastMapper's own ValidateInput dereferences them: a
  /// crash in VTK 9.1 and 9.2), then renders as the superclass does.
  /// Volumes beyond the GPU's 3D texture limit are split into blocks
  /// (SetPartitions, with a warning; skipping is off for them).
  void Render(vtkRenderer* ren, vtkVolume* vol) override;

protected:
  vtkBVHVolumeMapper();
  ~vtkBVHVolumeMapper() override;

  void GPURender(vtkRenderer* ren, vtkVolume* vol) override;

  bool EmptySpaceSkipping = true;
  int RegionSize = 0;
  int RegionSizeByCost = -1;
  double CostModelNodeWeight = -1.0;
  double CostModelEditInterval = 0.5;
  bool CostModelInBackground = true;
  double LastRegionChoiceTime = 0.0;
  double EstimatedSamples = 0.0;
  double EstimatedNodeVisits = 0.0;
  double EstimatedSamplesWithoutSkipping = 0.0;
  int ClusteringMethod = GREEDY_BOXES;
  double MaxEmptyFraction = 0.0;
  bool TightBoxes = true;
  bool TightBoxesActive = false;
  double MaxActiveFraction = 0.9;
  int DiagnosticMode = DIAGNOSTIC_OFF;
  double DiagnosticScale = 64.0;
  bool DiagnosticCounts = false;
  int InLoopRequery = -1;
  int IntervalsPerQuery = 16;
  double IntervalMergeGap = -1.0;
  bool ExactSamplePositions = true;
  int WholeVolumeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  bool WholeVolumeLatticeActive = false;

  int Threading = THREADING_AUTO;
  std::string ThreadingDescription;
  bool SkippingActive = false;
  std::string SkippingStatus = "not rendered yet";
  int EffectiveRegionSize[3] = { 0, 0, 0 };
  vtkIdType NumberOfRegions = 0;
  vtkIdType NumberOfActiveRegions = 0;
  vtkIdType NumberOfClusters = 0;
  vtkIdType NumberOfBVHNodes = 0;
  double LastRegionGridTime = 0.0;
  double LastActivityTime = 0.0;
  double LastClusteringTime = 0.0;
  double LastBVHBuildTime = 0.0;
  double LastUploadTime = 0.0;
  vtkIdType RegionGridBuilds = 0;
  vtkIdType ActivityPasses = 0;
  vtkIdType ClusteringPasses = 0;
  vtkIdType BVHBuilds = 0;
  vtkIdType BVHUploads = 0;
  vtkIdType ClustersFromCostModel = 0;
  vtkIdType HostMemoryBytes = 0;
  vtkIdType GPUMemoryBytes = 0;
  int NodeLayoutActive = 0;
  int JumpCodingActive = 0;

private:
  vtkBVHVolumeMapper(const vtkBVHVolumeMapper&) = delete;
  void operator=(const vtkBVHVolumeMapper&) = delete;

  friend class vtkBVHVolumeShaderPass;
  /// Decides whether this frame skips, brings the BVH up to date and uploads it.
  void UpdateSkipping(vtkRenderer* ren, vtkVolume* vol);
  /// The region edge this frame renders with: RegionSize, the automatic
  /// size, or the cost model's choice (RegionSizeByCost).
  /// `params`, `key`: this frame's makeActivityParams (null when the
  /// property cannot be skipped over: the automatic size).
  int ChooseRegionSize(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
    const bvhv::VolumeView& view, vtkDataArray* scalars, const bvhv::ActivityParams* params,
    const std::string& key);
  /// The step VTK's ray caster takes (vtkOpenGLGPUVolumeRayCastMapper's
  /// UpdateSamplingDistance), in world units: with AutoAdjustSampleDistances
  /// (ParaView while the camera moves) the smallest world spacing over the
  /// last frame's ReductionFactor, SampleDistance ignored; else the locked
  /// spacing-adjusted distance or SampleDistance.
  double StepDistance(vtkVolume* vol, vtkImageData* input);
  /// The smallest spacing in world units (through the volume's matrix).
  double SmallestWorldSpacing(vtkVolume* vol, const double spacing[3]) const;
  /// The leaves' screen coverage for this frame (vtkBVHVolumeCoverage.h).
  void UpdateCoverage(vtkRenderer* ren, vtkVolume* vol);
  /// Per volume: rebuilds the region min/max grid when the data or the
  /// region edge `size` changed. Returns whether tight boxes apply.
  bool UpdateRegionGrid(
    vtkVolume* vol, const bvhv::VolumeView& view, vtkDataArray* scalars, int size);
  /// Per TF: activity, clusters and BVH when their inputs changed (`key`
  /// and `params` from makeActivityParams; the tables are filled here).
  void UpdateClusters(
    vtkVolume* vol, bool tight, const std::string& key, bvhv::ActivityParams& params);
  /// Brings the node texture of this context up to date; false (skipping
  /// off, with a VTK error) when it cannot be created.
  bool UploadNodes(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input);
  /// The shader variant and uniforms' values for this frame's skipping.
  void ConfigurePass(const bvhv::ActivityParams& params);
  /// Turns skipping off for this frame with `status`.
  void SkippingOff(const std::string& status);
  /// Decides whether this frame uses the whole-volume lattice; sets its uniforms' values.
  void UpdateLattice();
  /// Whether any assembled input's texture is split into blocks (SetPartitions).
  bool HasPartitionedTexture();
  /// Why skipping cannot run for this input and property; empty if it can.
  std::string UnsupportedReason(vtkVolume* vol);
  void SetShaderParameters(vtkShaderProgram* program);
  void WarnOnce(const std::string& reason);
  /// Sets partitions when the input exceeds `limit` (GL_MAX_3D_TEXTURE_SIZE)
  /// voxels on an axis (and clears the ones it set when it no longer does).
  void PartitionForTextureLimit(int limit);
  /// False (with a VTK error) when an input is neither vtkImageData nor vtkRectilinearGrid.
  bool InputsAreSupported();
  /// A mapper shared by several vtkVolumes: hands VTK's input helper the
  /// volume about to be drawn so that the superclass keeps its 3D texture
  /// (see vtkBVHVolumeMapperInput.cxx).
  void KeepVolumeTexture(vtkVolume* vol);
  bool AutoPartitioned = false;
  unsigned short AutoPartitions[3] = { 1, 1, 1 };

  class vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
