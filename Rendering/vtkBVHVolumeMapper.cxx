// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeMapper per edit: which skipping applies (UpdateSkipping), the
// region size, the region grid, activity and clusters, the BVH upload and
// the shader pass's configuration. Per frame: vtkBVHVolumeMapperRender.cxx;
// the input: vtkBVHVolumeMapperInput.cxx; the state:
// vtkBVHVolumeMapperInternals.h.
#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeMapperInternals.h"

#include "vtkBVHVolumeActivity.h"
#include "vtkBVHVolumeCostModel.h"
#include "vtkBVHVolumeLattice.h"
#include "vtkBVHVolumeNodeTextures.h"
#include "vtkBVHVolumeShaderPass.h"
#include "vtkBVHVolumeThreads.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPointData.h"
#include "vtkRectilinearGrid.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include "EmptySpaceSkipper.h"
#include "LinearBvh.h"
#include "RegionGrid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

vtkStandardNewMacro(vtkBVHVolumeMapper);

namespace
{
double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
    .count();
}

} // namespace

//------------------------------------------------------------------------------
vtkBVHVolumeMapper::vtkBVHVolumeMapper()
  : Internals(new vtkInternals(&this->Threading))
{
  this->Internals->Pass->SetOwner(this);
}

//------------------------------------------------------------------------------
vtkBVHVolumeMapper::~vtkBVHVolumeMapper()
{
  // Volumes may outlive the mapper and keep the pass in their keys: make it inert.
  this->Internals->Pass->SetOwner(nullptr);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  // VTK calls this per window (also when one is finalized): release that
  // window's node textures only (one per volume drawn there).
  if (this->Internals->Textures.release(window, this->Internals->NodeTexture))
  {
    this->Internals->NodeTexture = nullptr; // it was this frame's
  }
  this->Internals->Coverage.release(window);
  this->GPUMemoryBytes = this->Internals->Textures.bytes();
  this->Superclass::ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::WarnOnce(const std::string& reason)
{
  if (this->Internals->Warned.insert(reason).second)
  {
    vtkWarningMacro(<< "Empty-space skipping is off: " << reason
                    << "; rendering as vtkOpenGLGPUVolumeRayCastMapper.");
  }
}

/// Skipping turns itself off when the cost model's samples plus
/// kNodeVisitAgainstSample per BVH node visit exceed kSkipMustSave times its
/// samples without skipping. One per visit, not the size choice's
/// CostModelNodeWeight: on an NVIDIA H200 (2026-12-24, five volumes at steps
/// of 0.5-10 voxels, gpu-opt-notes-2026-12-22.md, "Skipping off where the
/// model says it loses") every case above a ratio of 1 took 1.00-1.20x the
/// time with skipping of the time without. The margin of 0.9: the one case
/// between 0.9 and 1 that lost, stent at ten voxels (ratio 0.95, 1.08-1.29x
/// in three runs on two H200s), and frog there (0.93, 0.97-1.09x, even); no
/// case below 0.9 lost (composite, MIP and isosurface frames, "The skip rule
/// outside composite").
constexpr double kNodeVisitAgainstSample = 1.0;
constexpr double kSkipMustSave = 0.9;

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::SkippingOff(const std::string& status)
{
  this->SkippingActive = false;
  this->TightBoxesActive = false;
  this->SkippingStatus = status;
  this->Internals->Pass->Configure(false, false, 0, false, true);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateSkipping(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  in.Pass->AttachTo(vol);
  in.Pass->SetSoftwareGL(in.Software());
  in.TakeAllSamples = false;
  if (!this->EmptySpaceSkipping)
  {
    this->SkippingOff("off (EmptySpaceSkipping is false)");
    if (this->DiagnosticMode != DIAGNOSTIC_OFF && this->UnsupportedReason(vol).empty())
    {
      // The diagnostic image of the stock ray: the counting code, every sample taken.
      in.TakeAllSamples = true;
      in.Pass->Configure(true, false, this->DiagnosticMode, this->DiagnosticCounts, true);
    }
    return;
  }
  if (ren && ren->GetSelector())
  {
    // vtkHardwareSelector's passes write the id of the voxel where the ray
    // ends (g_dataPos after the loop); a skipping ray ends elsewhere when it
    // leaves through empty space, so selection renders the stock rays.
    this->SkippingOff("off for this render: a vtkHardwareSelector pass (stock rays)");
    return;
  }
  std::string problem = this->UnsupportedReason(vol);
  vtkDataSet* input = this->GetInput();
  vtkImageData* image = vtkImageData::SafeDownCast(input);
  vtkRectilinearGrid* rectilinear = vtkRectilinearGrid::SafeDownCast(input);
  in.Rectilinear = rectilinear != nullptr;
  vtkWindow* failed = in.ShaderFailedWindow[in.Rectilinear ? 1 : 0];
  if (failed && ren && failed == ren->GetRenderWindow())
  {
    this->SkippingOff("off: " + bvhv::rendering::shaderFailure);
    return;
  }
  vtkDataArray* scalars = nullptr;
  bvhv::VolumeView view;
  if (problem.empty())
  {
    int cellFlag = 0;
    scalars = input ? vtkAbstractMapper::GetScalars(input, this->ScalarMode, this->ArrayAccessMode,
                        this->ArrayId, this->ArrayName, cellFlag)
                    : nullptr;
    problem = scalars ? bvhv::rendering::makeVolumeView(input, scalars, cellFlag, view)
                      : std::string("the input has no scalars to render");
    if (problem.empty() && rectilinear)
    {
      problem = bvhv::rendering::rectilinearAxes(rectilinear, vol, cellFlag, in.Axes);
    }
  }
  bvhv::ActivityParams params;
  if (problem.empty())
  {
    // The opacity inputs, once per frame (no table sampled yet): the cost
    // model and the per-TF step share them; a property skipping cannot
    // cover is reported after the grid, as the per-TF step's problem.
    std::string key;
    problem = bvhv::rendering::makeActivityParams(this, vol->GetProperty(), scalars, params, key);
    const int size =
      this->ChooseRegionSize(ren, vol, image, view, scalars, problem.empty() ? &params : nullptr, key);
    const bool tight = this->UpdateRegionGrid(vol, view, scalars, size);
    if (problem.empty())
    {
      this->UpdateClusters(vol, tight, key, params);
    }
  }
  if (!problem.empty())
  {
    this->WarnOnce(problem);
    this->SkippingOff("off: " + problem);
    return;
  }

  const double activeFraction =
    double(this->NumberOfActiveRegions) / double(std::max<vtkIdType>(1, this->NumberOfRegions));
  if (activeFraction > this->MaxActiveFraction)
  {
    std::ostringstream s;
    s << "off: " << static_cast<int>(activeFraction * 100.0 + 0.5)
      << "% of the regions are active (more than MaxActiveFraction)";
    this->SkippingOff(s.str());
    return;
  }
  // MaxActiveFraction 1 keeps skipping on wherever it applies (the tests
  // that exercise the skipping shader in every scene set it).
  if (this->MaxActiveFraction < 1.0 && in.SizeByCost &&
    this->EstimatedSamplesWithoutSkipping > 0.0 &&
    this->EstimatedSamples + kNodeVisitAgainstSample * this->EstimatedNodeVisits >
      kSkipMustSave * this->EstimatedSamplesWithoutSkipping)
  {
    // The walk costs more than the samples it saves: coarse steps (VTK's
    // auto-adjusted ones while the camera moves: a few samples a ray) over
    // a dense volume.
    std::ostringstream s;
    s << "off: the cost model estimates " << this->EstimatedSamples << " samples and "
      << this->EstimatedNodeVisits << " node visits with skipping against "
      << this->EstimatedSamplesWithoutSkipping << " samples without";
    this->SkippingOff(s.str());
    return;
  }
  if (this->UploadNodes(ren, vol, image))
  {
    this->ConfigurePass(params);
  }
}

//------------------------------------------------------------------------------
vtkIdType vtkBVHVolumeMapper::GetRegionChoicesDeferred()
{
  return static_cast<vtkIdType>(this->Internals->Cost.deferred());
}

//------------------------------------------------------------------------------
vtkIdType vtkBVHVolumeMapper::GetRegionChoices()
{
  return static_cast<vtkIdType>(this->Internals->Cost.choices());
}

//------------------------------------------------------------------------------
vtkIdType vtkBVHVolumeMapper::GetRegionChoicesInBackground()
{
  return static_cast<vtkIdType>(this->Internals->Cost.backgroundChoices());
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::WaitForRegionChoice()
{
  this->Internals->Cost.wait();
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::SetThreading(int mode)
{
  mode = std::max<int>(THREADING_AUTO, std::min<int>(THREADING_VTK_SMP, mode));
  if (mode != this->Threading)
  {
    this->Internals->Cost.wait(); // its worker's loops read Threading
    this->Threading = mode;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkBVHVolumeMapper::ChooseRegionSize(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
  const bvhv::VolumeView& view, vtkDataArray* scalars, const bvhv::ActivityParams* params,
  const std::string& key)
{
  vtkInternals& in = *this->Internals;
  in.SizeByCost = false;
  // RegionSizeByCost -1: the cost model on hardware GL only.
  const bool byCost =
    this->RegionSizeByCost < 0 ? !in.Software() : this->RegionSizeByCost > 0;
  if (this->RegionSize > 0 || !byCost)
  {
    in.Cost.clear(); // the candidates' grids are not needed
    return this->RegionSize > 0 ? this->RegionSize : bvhv::automaticRegionSize(view.dims);
  }
  const int automatic = bvhv::automaticRegionSize(view.dims);
  if (!input)
  {
    in.Cost.clear(); // its CPU rays are a vtkImageData's: a vtkRectilinearGrid takes the automatic size
    return automatic;
  }
  if (!params)
  {
    return automatic; // the per-TF step reports the problem
  }
  const double sampleDistance = this->StepDistance(vol, input);
  const int size =
    in.Cost.choose(this, ren, vol, input, view, scalars, *params, key, sampleDistance, in.Software(),
      this->CostModelEditInterval, this->CostModelInBackground);
  const auto& stats = in.Cost.stats();
  this->LastRegionChoiceTime = stats.ms;
  this->EstimatedSamples = stats.samples;
  this->EstimatedNodeVisits = stats.nodes;
  this->EstimatedSamplesWithoutSkipping = stats.everySample;
  in.SizeByCost = size > 0;
  return size > 0 ? size : automatic;
}

//------------------------------------------------------------------------------
double vtkBVHVolumeMapper::StepDistance(vtkVolume* vol, vtkImageData* input)
{
  double spacing[3];
  input->GetSpacing(spacing);
  if (this->AutoAdjustSampleDistances)
  {
    const double smallest = this->SmallestWorldSpacing(vol, spacing);
    const double factor = this->ReductionFactor;
    return factor < 1.0 && factor > 0.0 ? smallest / factor : smallest;
  }
  return this->LockSampleDistanceToInputSpacing
    ? this->SpacingAdjustedSampleDistance(spacing, input->GetExtent())
    : this->SampleDistance;
}

//------------------------------------------------------------------------------
double vtkBVHVolumeMapper::SmallestWorldSpacing(vtkVolume* vol, const double spacing[3]) const
{
  vtkMatrix4x4* m = vol->GetMatrix();
  double smallest = VTK_DOUBLE_MAX;
  for (int i = 0; i < 3; ++i)
  {
    double norm2 = 0.0;
    for (int r = 0; r < 3; ++r)
    {
      norm2 += m->GetElement(r, i) * m->GetElement(r, i);
    }
    smallest = std::min(smallest, std::fabs(spacing[i] * std::sqrt(norm2)));
  }
  return smallest;
}

//------------------------------------------------------------------------------
bool vtkBVHVolumeMapper::UpdateRegionGrid(
  vtkVolume* vol, const bvhv::VolumeView& view, vtkDataArray* scalars, int size)
{
  vtkInternals& in = *this->Internals;
  const int apron = bvhv::rendering::needsGradients(vol->GetProperty(), view.components) ? 2 : 1;
  // Tight boxes: the grid holds half-edge regions, clustered in 2^3 blocks.
  const bool tight = this->TightBoxes && bvhv::tightBoxesApply(view.dims, size);
  const int gridSize = tight ? size / 2 : size;
  this->TightBoxesActive = tight;
  this->EffectiveRegionSize[0] = this->EffectiveRegionSize[1] = this->EffectiveRegionSize[2] = size;
  // Keyed on the scalar array itself (not the image): ParaView re-delivers
  // pieces as new image objects around the same array.
  const vtkMTimeType dataTime = scalars->GetMTime();
  if (in.GridValid && in.GridScalars == scalars && in.GridDataTime == dataTime &&
    in.GridDims[0] == view.dims.x && in.GridDims[1] == view.dims.y && in.GridDims[2] == view.dims.z &&
    in.GridRegionSize[0] == gridSize && in.GridApron == apron)
  {
    return tight;
  }
  auto t0 = std::chrono::steady_clock::now();
  if (const bvhv::RegionGrid* chosen = in.Cost.grid(scalars, gridSize, apron))
  {
    in.Skipper.setRegionGrid(*chosen); // the cost model built it: a copy, not a build
  }
  else
  {
    bvhv::RegionGridConfig config;
    config.regionSize = glm::ivec3(gridSize);
    config.apron = apron;
    in.Skipper.setRegionGrid(bvhv::RegionGrid::build(view, config, in.Parallel));
    ++this->RegionGridBuilds;
  }
  this->LastRegionGridTime = msSince(t0);
  in.GridValid = true;
  in.GridScalars = scalars;
  in.GridDataTime = dataTime;
  in.GridDims[0] = view.dims.x;
  in.GridDims[1] = view.dims.y;
  in.GridDims[2] = view.dims.z;
  for (int a = 0; a < 3; ++a)
  {
    in.TexToVoxel[a] = static_cast<float>(in.GridDims[a]);
    in.GridMax[a] = static_cast<float>(in.GridDims[a] - 1); // last voxel index
  }
  in.GridRegionSize[0] = in.GridRegionSize[1] = in.GridRegionSize[2] = gridSize;
  in.GridApron = apron;
  return tight;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateClusters(
  vtkVolume* vol, bool tight, const std::string& key, bvhv::ActivityParams& params)
{
  vtkInternals& in = *this->Internals;
  vtkVolumeProperty* prop = vol->GetProperty();
  bvhv::ClusteringConfig clustering;
  clustering.method = this->ClusteringMethod == SAT_CUBES ? bvhv::ClusteringMethod::SatCubes
                                                          : bvhv::ClusteringMethod::GreedyBoxes;
  clustering.maxEmptyFraction = this->MaxEmptyFraction;
  clustering.blockFactor = tight ? 2 : 1;
  clustering.wrapLowFaces = in.Rectilinear; // see vtkBVHVolumeRectilinear.h
  clustering.collapseAreaRatio = bvhv::rendering::treeCollapseRatio();
  std::ostringstream k;
  k << key << "|c" << this->ClusteringMethod << "|e" << this->MaxEmptyFraction << "|b"
    << clustering.blockFactor << "|w" << clustering.wrapLowFaces << "|l"
    << clustering.collapseAreaRatio;
  const std::string clusterKey = k.str();
  in.SelectOwner(vol);
  if (clusterKey != in.Skipper.tag())
  {
    // The cost model's candidate at this grid, when it was just updated with
    // this opacity (its choice this frame, or a background one taken this
    // frame), holds these bits, boxes and BVH already: copied, not computed.
    const bvhv::EmptySpaceSkipper* chosen =
      in.Cost.chosenState(in.GridScalars, key, in.GridRegionSize[0], in.GridApron);
    if (chosen && in.Skipper.adopt(*chosen, clustering))
    {
      ++this->ClustersFromCostModel;
      this->LastActivityTime = this->LastClusteringTime = this->LastBVHBuildTime = 0.0;
    }
    else
    {
      bvhv::rendering::fillOpacityTables(prop, params);
      const auto before = in.Skipper.counters();
      in.Skipper.update(params, clustering);
      const auto& after = in.Skipper.counters();
      this->ActivityPasses += after.activityPasses - before.activityPasses;
      this->ClusteringPasses += after.clusterPasses - before.clusterPasses;
      this->BVHBuilds += after.bvhBuilds - before.bvhBuilds;
      this->LastActivityTime = in.Skipper.timings().activityMs;
      this->LastClusteringTime = in.Skipper.timings().clusteringMs;
      this->LastBVHBuildTime = in.Skipper.timings().bvhMs;
    }
    in.Skipper.setTag(clusterKey);
  }
  const auto& grid = in.Skipper.regionGrid();
  this->NumberOfRegions = static_cast<vtkIdType>(grid.regionCount());
  this->NumberOfActiveRegions = static_cast<vtkIdType>(in.Skipper.activeRegions());
  this->NumberOfClusters = static_cast<vtkIdType>(in.Skipper.boxes().size());
  this->NumberOfBVHNodes = static_cast<vtkIdType>(in.Skipper.bvh().nodes.size());
  this->HostMemoryBytes = static_cast<vtkIdType>(in.Skipper.memoryBytes() + in.Cost.memoryBytes());
}

//------------------------------------------------------------------------------
bool vtkBVHVolumeMapper::UploadNodes(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input)
{
  vtkInternals& in = *this->Internals;
  vtkOpenGLRenderWindow* context = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  const auto t0 = std::chrono::steady_clock::now();
  glm::vec3 eye(0.0f);
  // The view-order probe orders in voxel index space: a vtkImageData's.
  const bool viewOrder = input && bvhv::rendering::viewOrderProbe();
  if (viewOrder)
  {
    eye = bvhv::rendering::eyeInVoxels(ren, vol, input);
  }
  const bvhv::rendering::NodeTextures::Result nodes = in.Textures.update(context, vol,
    in.Skipper.bvh(), in.Skipper.build(), bvhv::rendering::nodeLayoutProbe(),
    viewOrder ? &eye : nullptr, in.Rectilinear ? &in.Axes : nullptr,
    glm::vec3(in.GridMax[0], in.GridMax[1], in.GridMax[2]));
  in.NodeTexture = nodes.texture;
  if (!nodes.texture)
  {
    vtkErrorMacro(<< nodes.error);
    this->GPUMemoryBytes = in.Textures.bytes();
    this->SkippingOff("off: the BVH node texture could not be created");
    return false;
  }
  if (nodes.uploaded)
  {
    this->GPUMemoryBytes = in.Textures.bytes();
    this->LastUploadTime = msSince(t0);
    ++this->BVHUploads;
  }
  this->NodeLayoutActive = nodes.layout;
  return true;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::ConfigurePass(const bvhv::ActivityParams& params)
{
  vtkInternals& in = *this->Internals;
  const bvhv::SkipLoopConfig loop = bvhv::rendering::skipLoopConfig(this, params, in.Software());
  in.PadSteps = loop.padSteps;
  in.MergeGap = loop.mergeGap;
  in.Pass->SetExactPositions(this->ExactSamplePositions);
  in.Pass->SetNodeLayout(this->NodeLayoutActive);
  in.Pass->SetRectilinear(in.Rectilinear);
  // The screen coverage maps voxel indices through a vtkImageData's index
  // transform (not with a negative spacing: VTK's texture runs the other
  // way there); a vtkRectilinearGrid's rays walk its own coordinates.
  vtkImageData* image = vtkImageData::SafeDownCast(this->GetInput());
  double spacing[3] = { 0.0, 0.0, 0.0 };
  if (image)
  {
    image->GetSpacing(spacing);
  }
  const bool positive = spacing[0] > 0.0 && spacing[1] > 0.0 && spacing[2] > 0.0;
  in.Pass->SetCoverage(image && positive && !in.Rectilinear && !in.CoverageFailed &&
    bvhv::rendering::coverageProbe());
  in.Pass->Configure(true, params.blend == bvhv::BlendMode::Isosurface, this->DiagnosticMode,
    this->DiagnosticCounts, loop.inLoopRequery, loop.k);
  this->SkippingActive = true;
  this->SkippingStatus = "on";
}
