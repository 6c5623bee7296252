// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeMapper.h"

#include "vtkBVHVolumeActivity.h"
#include "vtkBVHVolumeCostModel.h"
#include "vtkBVHVolumeLattice.h"
#include "vtkBVHVolumeNodeTextures.h"
#include "vtkBVHVolumeShaderPass.h"
#include "vtkBVHVolumeThreads.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPointData.h"
#include "vtkRectilinearGrid.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include "EmptySpaceSkipper.h"
#include "LinearBvh.h"
#include "RegionGrid.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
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

const std::string shaderFailure =
  "the skipping ray-cast shader did not compile on this GL (VTK's error above has the log)";

} // namespace

class vtkBVHVolumeMapper::vtkInternals
{
public:
  explicit vtkInternals(const int* threading)
    : Parallel(bvhv::rendering::mapperParallelFor(threading))
    , Skipper(Parallel)
    , Cost{ Parallel }
  {
  }

  bvhv::ParallelFor Parallel; // Threading's loop

  bvhv::EmptySpaceSkipper Skipper;
  vtkNew<vtkBVHVolumeShaderPass> Pass;

  // What the region grid was built from.
  bool GridValid = false;
  vtkDataArray* GridScalars = nullptr;
  vtkMTimeType GridDataTime = 0;
  int GridDims[3] = { 0, 0, 0 };
  int GridRegionSize[3] = { 0, 0, 0 };
  int GridApron = 0;

  // A vtkRectilinearGrid input's coordinates (this frame's; Rectilinear
  // false for a vtkImageData): node bounds are mapped to them.
  bool Rectilinear = false;
  bvhv::rendering::AxisCoordinates Axes;

  // The volumes this mapper drew: each keeps its own bits, clusters, BVH and
  // node textures (the skipper's owners), freed once the volume is deleted.
  std::map<const void*, vtkWeakPointer<vtkVolume>> Owners;
  void SelectOwner(vtkVolume* vol)
  {
    for (auto it = this->Owners.begin(); it != this->Owners.end();)
    {
      if (it->second)
      {
        ++it;
        continue;
      }
      this->Skipper.drop(it->first);
      this->Textures.drop(it->first);
      it = this->Owners.erase(it);
    }
    this->Owners[vol] = vol;
    this->Skipper.select(vol);
  }

  // The region-size cost model (RegionSizeByCost).
  bvhv::rendering::RegionSizeCost Cost;

  // The node texture of each GL context (a mapper shown in several
  // windows); NodeTexture is this frame's.
  bvhv::rendering::NodeTextures Textures;
  vtkTextureObject* NodeTexture = nullptr;

  // GL_MAX_3D_TEXTURE_SIZE of the window it was queried in.
  vtkWindow* LimitWindow = nullptr;
  int MaxTexture3D = 0;

  // Uniforms.
  float TexToVoxel[3] = { 1.f, 1.f, 1.f };
  float GridMax[3] = { 0.f, 0.f, 0.f };
  float PadSteps = 0.f;
  float MergeGap = 1.f;
  int SoftwareGL = -1; // unknown until the first render
  // The render window whose GL did not compile or link the skipping shader,
  // for a vtkImageData or a vtkRectilinearGrid input: skipping stays off
  // there for that kind of input (another window tries again).
  vtkWeakPointer<vtkWindow> ShaderFailedWindow[2];

  /// Whether this mapper's GL is a software rasteriser (asked once; it runs
  /// masked code on every step: see vtkBVHVolumeStepFS.glsl).
  bool Software()
  {
    if (this->SoftwareGL < 0)
    {
      this->SoftwareGL = vtkBVHVolumeShaderPass::IsSoftwareGL() ? 1 : 0;
    }
    return this->SoftwareGL == 1;
  }
  // Whole-volume lattice (vtkBVHVolumeLatticeFS.glsl).
  bvhv::rendering::Lattice Lattice;
  bool TakeAllSamples = false; // diagnostics with skipping off

  std::set<std::string> Warned;
};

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
    this->SkippingOff("off: " + shaderFailure);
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
  if (this->UploadNodes(ren, vol, image))
  {
    this->ConfigurePass(params);
  }
}

//------------------------------------------------------------------------------
int vtkBVHVolumeMapper::ChooseRegionSize(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
  const bvhv::VolumeView& view, vtkDataArray* scalars, const bvhv::ActivityParams* params,
  const std::string& key)
{
  vtkInternals& in = *this->Internals;
  if (this->RegionSize > 0 || !this->RegionSizeByCost)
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
  double spacing[3];
  input->GetSpacing(spacing);
  const double sampleDistance = this->LockSampleDistanceToInputSpacing
    ? this->SpacingAdjustedSampleDistance(spacing, input->GetExtent())
    : this->SampleDistance;
  const int size =
    in.Cost.choose(this, ren, vol, input, view, scalars, *params, key, sampleDistance, in.Software());
  const auto& stats = in.Cost.stats();
  this->LastRegionChoiceTime = stats.ms;
  this->EstimatedSamples = stats.samples;
  this->EstimatedNodeVisits = stats.nodes;
  return size > 0 ? size : automatic;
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
  in.GridRegionSize[0] = in.GridRegionSize[1] = in.GridRegionSize[2] = gridSize;
  in.GridApron = apron;
  return tight;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateClusters(
  vtkVolume* vol, bool tight, std::string key, bvhv::ActivityParams& params)
{
  vtkInternals& in = *this->Internals;
  vtkVolumeProperty* prop = vol->GetProperty();
  bvhv::ClusteringConfig clustering;
  clustering.method = this->ClusteringMethod == SAT_CUBES ? bvhv::ClusteringMethod::SatCubes
                                                          : bvhv::ClusteringMethod::GreedyBoxes;
  clustering.maxEmptyFraction = this->MaxEmptyFraction;
  clustering.blockFactor = tight ? 2 : 1;
  clustering.wrapLowFaces = in.Rectilinear; // see vtkBVHVolumeRectilinear.h
  {
    std::ostringstream k;
    k << key << "|c" << this->ClusteringMethod << "|e" << this->MaxEmptyFraction << "|b"
      << clustering.blockFactor << "|w" << clustering.wrapLowFaces;
    key = k.str();
  }
  in.SelectOwner(vol);
  if (key != in.Skipper.tag())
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
    in.Skipper.setTag(key);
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
    viewOrder ? &eye : nullptr, in.Rectilinear ? &in.Axes : nullptr);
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
  for (int a = 0; a < 3; ++a)
  {
    const int d = in.GridDims[a];
    in.TexToVoxel[a] = static_cast<float>(d);
    in.GridMax[a] = static_cast<float>(d - 1);
  }
  const bvhv::SkipLoopConfig loop = bvhv::rendering::skipLoopConfig(this, params, in.Software());
  in.PadSteps = loop.padSteps;
  in.MergeGap = loop.mergeGap;
  in.Pass->SetExactPositions(this->ExactSamplePositions);
  in.Pass->SetNodeLayout(this->NodeLayoutActive);
  in.Pass->SetRectilinear(in.Rectilinear);
  in.Pass->Configure(true, params.blend == bvhv::BlendMode::Isosurface, this->DiagnosticMode,
    this->DiagnosticCounts, loop.inLoopRequery, loop.k);
  this->SkippingActive = true;
  this->SkippingStatus = "on";
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::SetShaderParameters(vtkShaderProgram* program)
{
  vtkInternals& in = *this->Internals;
  if (in.Pass->GetLattice())
  {
    bvhv::rendering::setLatticeUniforms(program, in.Lattice);
  }
  if (!in.Pass->GetSkipping())
  {
    return;
  }
  if (in.TakeAllSamples)
  {
    program->SetUniformi("in_bvhActive", 0);
    program->SetUniformf("in_bvhDiagnosticScale", static_cast<float>(this->DiagnosticScale));
    return;
  }
  // A partitioned texture (set after our check, e.g. on the first frame)
  // has per-block texture coordinates: take every sample this frame.
  const bool usable = in.NodeTexture != nullptr && !this->HasPartitionedTexture();
  program->SetUniformi("in_bvhActive", usable ? 1 : 0);
  if (!usable)
  {
    return;
  }
  in.NodeTexture->Activate();
  program->SetUniformi("in_bvhNodes", in.NodeTexture->GetTextureUnit());
  program->SetUniformi("in_bvhTexWidth", static_cast<int>(in.NodeTexture->GetWidth()));
  program->SetUniform3f("in_bvhGridMax", in.GridMax);
  program->SetUniformf("in_bvhMargin", 1.0f / 64.0f);
  program->SetUniform3f("in_bvhTexToVoxel", in.TexToVoxel);
  program->SetUniformf("in_bvhPadSteps", in.PadSteps);
  program->SetUniformf("in_bvhNever", -3.4e38f);
  program->SetUniformf("in_bvhMergeGap", in.MergeGap);
  program->SetUniformf("in_bvhDiagnosticScale", static_cast<float>(this->DiagnosticScale));
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  if (!this->InputsAreSupported())
  {
    return;
  }
  vtkOpenGLRenderWindow* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  vtkInternals& in = *this->Internals;
  if (window && (in.LimitWindow != window || in.MaxTexture3D <= 0))
  {
    GLint queried = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &queried);
    in.LimitWindow = window;
    in.MaxTexture3D = static_cast<int>(queried);
  }
  if (window)
  {
    this->PartitionForTextureLimit(in.MaxTexture3D);
  }
  // GPURender overwrites this; it stays when the superclass refuses the input.
  this->SkippingActive = false;
  this->SkippingStatus = "off: nothing rendered (VTK refused the input: see its error)";
  this->Superclass::Render(ren, vol);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateLattice()
{
  vtkInternals& in = *this->Internals;
  std::string mapperReason;
  if (this->GetNumberOfInputConnections(0) != 1)
  {
    mapperReason = "several inputs";
  }
  else if (this->GetNumberOfClippingPlanes() > 0)
  {
    mapperReason = "clipping planes (they move the ray start)";
  }
  else if (this->AutoPartitioned || this->HasPartitionedTexture())
  {
    mapperReason = "a partitioned texture";
  }
  const bvhv::rendering::LatticeDecision d = bvhv::rendering::wholeVolumeLattice(
    vtkImageData::SafeDownCast(this->GetInput()), this->WholeVolumeExtent, mapperReason, in.Lattice);
  this->WholeVolumeLatticeActive = d.applies;
  if (!d.reason.empty())
  {
    const std::string message = "WholeVolumeExtent is not applied: " + d.reason +
      "; the piece's rays start on its own box (the image differs from the whole volume's)";
    if (in.Warned.insert(message).second)
    {
      vtkWarningMacro(<< message);
    }
  }
  in.Pass->SetLattice(d.applies);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::GPURender(vtkRenderer* ren, vtkVolume* vol)
{
  this->UpdateLattice();
  this->UpdateSkipping(ren, vol);
  // A locked sample distance is derived from the input's extent (VTK's
  // SpacingAdjustedSampleDistance); a piece takes the whole volume's.
  // Set without Modified() for this render only (a modified mapper rebuilds
  // its shader every frame).
  const vtkTypeBool lock = this->LockSampleDistanceToInputSpacing;
  const float sampleDistance = this->SampleDistance;
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (this->WholeVolumeLatticeActive && lock && !this->AutoAdjustSampleDistances && input)
  {
    double spacing[3];
    input->GetSpacing(spacing);
    int pieceExtent[6], wholeExtent[6];
    input->GetExtent(pieceExtent);
    std::copy(this->WholeVolumeExtent, this->WholeVolumeExtent + 6, wholeExtent);
    const double piece = this->SpacingAdjustedSampleDistance(spacing, pieceExtent);
    const double whole = this->SpacingAdjustedSampleDistance(spacing, wholeExtent);
    if (piece != whole)
    {
      this->LockSampleDistanceToInputSpacing = 0;
      this->SampleDistance = static_cast<float>(whole);
    }
  }
  this->KeepVolumeTexture(vol);
  vtkBVHVolumeShaderPass* pass = this->Internals->Pass;
  const unsigned long builds = pass->GetSkippingBuildCount();
  const unsigned long calls = pass->GetParameterCount();
  this->Superclass::GPURender(ren, vol);
  if (this->SkippingActive && pass->GetSkippingBuildCount() != builds &&
    pass->GetParameterCount() == calls)
  {
    // VTK built a skipping shader this frame and never asked for its
    // uniforms: the program did not compile or link (VTK printed the log)
    // and nothing was drawn. Draw this frame again with the stock shader.
    this->Internals->ShaderFailedWindow[this->Internals->Rectilinear ? 1 : 0] =
      ren->GetRenderWindow();
    this->WarnOnce(shaderFailure);
    this->SkippingOff("off: " + shaderFailure);
    this->Superclass::GPURender(ren, vol);
  }
  this->JumpCodingActive = this->SkippingActive && this->ExactSamplePositions
    ? this->Internals->Pass->GetJumpMode()
    : 0;
  this->LockSampleDistanceToInputSpacing = lock;
  this->SampleDistance = sampleDistance;
  if (this->Internals->NodeTexture)
  {
    this->Internals->NodeTexture->Deactivate();
  }
  if (this->SkippingActive && !this->Internals->Pass->GetLastInjectionOk())
  {
    this->WarnOnce("the stock shader template lacks an insertion point");
    this->SkippingActive = false;
    this->SkippingStatus = "off: the stock shader template lacks an insertion point";
  }
}
