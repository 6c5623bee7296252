// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeMapper.h"

#include "vtkBVHVolumeActivity.h"
#include "vtkBVHVolumeNodeTextures.h"
#include "vtkBVHVolumeShaderPass.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiVolume.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkShaderProgram.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeInputHelper.h"
#include "vtkVolumeProperty.h"
#include "vtkVolumeTexture.h"
#include "vtk_glew.h"

#include "EmptySpaceSkipper.h"
#include "LinearBvh.h"
#include "RegionGrid.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkBVHVolumeMapper);

namespace
{
double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
    .count();
}

/// The core's parallel loops, run by vtkSMPTools.
bvhv::ParallelFor smpParallelFor()
{
  return [](std::size_t n, std::size_t grain, const bvhv::RangeBody& body) {
    vtkSMPTools::For(0, static_cast<vtkIdType>(n), static_cast<vtkIdType>(std::max<std::size_t>(grain, 1)),
      [&body](vtkIdType begin, vtkIdType end) {
        body(static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
      });
  };
}

} // namespace

class vtkBVHVolumeMapper::vtkInternals
{
public:
  vtkInternals()
    : Skipper(smpParallelFor())
  {
  }

  bvhv::EmptySpaceSkipper Skipper;
  vtkNew<vtkBVHVolumeShaderPass> Pass;

  // What the region grid was built from.
  bool GridValid = false;
  vtkDataArray* GridScalars = nullptr;
  vtkMTimeType GridDataTime = 0;
  int GridDims[3] = { 0, 0, 0 };
  int GridRegionSize[3] = { 0, 0, 0 };
  int GridApron = 0;

  // What the activity bits were computed from.
  std::string ActivityKey;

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
  int SoftwareGL = -1; // unknown until the first render
  // Whole-volume lattice (vtkBVHVolumeLatticeFS.glsl).
  float LatScale[3] = { 1.f, 1.f, 1.f };
  float LatShift[3] = { 0.f, 0.f, 0.f };
  float LatWholeMin[3] = { 0.f, 0.f, 0.f };
  float LatWholeMax[3] = { 0.f, 0.f, 0.f };
  float LatPieceMin[3] = { 0.f, 0.f, 0.f };
  float LatPieceMax[3] = { 0.f, 0.f, 0.f };
  bool TakeAllSamples = false; // diagnostics with skipping off

  std::set<std::string> Warned;
};

//------------------------------------------------------------------------------
vtkBVHVolumeMapper::vtkBVHVolumeMapper()
  : Internals(new vtkInternals)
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
  // window's node texture only.
  vtkTextureObject* released = this->Internals->Textures.release(window);
  if (released && this->Internals->NodeTexture == released)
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
std::string vtkBVHVolumeMapper::UnsupportedReason(vtkVolume* vol)
{
  if (vol->IsA("vtkMultiVolume") || (this->GetNumberOfInputPorts() > 0 &&
      this->GetNumberOfInputConnections(0) > 1))
  {
    return "vtkMultiVolume and several inputs are not covered";
  }
  if (this->GetMaskInput() && this->GetMaskType() == LabelMapMaskType)
  {
    return "label-map masks are not covered";
  }
  vtkVolumeProperty* prop = vol->GetProperty();
  if (prop->GetTransferFunctionMode() != vtkVolumeProperty::TF_1D)
  {
    return "2D transfer functions are not covered";
  }
  if (this->GetBlendMode() == SLICE_BLEND)
  {
    return "slice blending samples one plane (nothing to skip)";
  }
  if (this->AutoPartitioned)
  {
    return "the volume exceeds the GPU's 3D texture limit and is rendered in blocks";
  }
  if (this->HasPartitionedTexture())
  {
    return "partitioned volume textures (SetPartitions) are not covered";
  }
  return std::string();
}

//------------------------------------------------------------------------------
bool vtkBVHVolumeMapper::HasPartitionedTexture()
{
  for (auto& input : this->AssembledInputs)
  {
    if (input.second.Texture)
    {
      const auto& parts = input.second.Texture->GetPartitions();
      if (parts[0] * parts[1] * parts[2] > 1)
      {
        return true;
      }
    }
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateSkipping(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;

  // Keep the pass in the volume's keys (appending, never replacing others).
  vtkInformation* keys = vol->GetPropertyKeys();
  if (!keys)
  {
    vtkNew<vtkInformation> fresh;
    vol->SetPropertyKeys(fresh);
    keys = fresh;
  }
  bool present = false;
  // With ImageSampleDistance != 1 VTK sizes its image-sample framebuffer by
  // the last pass's ActiveDrawBuffers; vtkOpenGLRenderPass's default is 0 (a
  // framebuffer without attachments: "Failed to attach ImageSampleFBO", then
  // a crash). Ours draws what the passes before it draw: at least one buffer.
  unsigned int drawBuffers = 1;
  for (int i = 0; keys->Has(vtkOpenGLRenderPass::RenderPasses()) &&
       i < keys->Length(vtkOpenGLRenderPass::RenderPasses());
       ++i)
  {
    vtkObjectBase* other = keys->Get(vtkOpenGLRenderPass::RenderPasses(), i);
    present = present || other == in.Pass.GetPointer();
    if (other != in.Pass.GetPointer())
    {
      drawBuffers = std::max(drawBuffers, static_cast<vtkOpenGLRenderPass*>(other)->GetActiveDrawBuffers());
    }
  }
  in.Pass->SetActiveDrawBuffers(drawBuffers);
  if (!present)
  {
    // Set at the end, not Append: vtkInformation::Append(ObjectBaseVectorKey)
    // registers the object twice and releases it once (VTK 9.1 and 9.2), so
    // the pass would never be freed (LeakSanitizer, TestLossless MapperLifetime).
    keys->Set(vtkOpenGLRenderPass::RenderPasses(), in.Pass,
      keys->Length(vtkOpenGLRenderPass::RenderPasses()));
  }

  auto off = [&](const std::string& status) {
    this->SkippingActive = false;
    this->TightBoxesActive = false;
    this->SkippingStatus = status;
    in.Pass->Configure(false, false, 0, false, true);
  };

  in.TakeAllSamples = false;
  if (!this->EmptySpaceSkipping)
  {
    off("off (EmptySpaceSkipping is false)");
    if (this->DiagnosticMode != DIAGNOSTIC_OFF && this->UnsupportedReason(vol).empty())
    {
      // The diagnostic image of the stock ray: the counting code, every sample taken.
      in.TakeAllSamples = true;
      in.Pass->Configure(true, false, this->DiagnosticMode, this->DiagnosticCounts, true);
    }
    return;
  }
  const std::string reason = this->UnsupportedReason(vol);
  if (!reason.empty())
  {
    this->WarnOnce(reason);
    off("off: " + reason);
    return;
  }

  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  int cellFlag = 0;
  vtkDataArray* scalars = input ? vtkAbstractMapper::GetScalars(input, this->ScalarMode,
                                    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag)
                                : nullptr;
  bvhv::VolumeView view;
  std::string viewProblem = scalars ? bvhv::rendering::makeVolumeView(input, scalars, cellFlag, view)
                                    : std::string("the input has no scalars to render");
  if (!viewProblem.empty())
  {
    this->WarnOnce(viewProblem);
    off("off: " + viewProblem);
    return;
  }

  // Per volume: region min/max.
  vtkVolumeProperty* prop = vol->GetProperty();
  const int apron = bvhv::rendering::needsGradients(prop, view.components) ? 2 : 1;
  auto regionsAt = [&view](int edge) {
    return std::size_t(bvhv::regionsAlongAxis(view.dims.x, edge)) *
      bvhv::regionsAlongAxis(view.dims.y, edge) * bvhv::regionsAlongAxis(view.dims.z, edge);
  };
  int size = this->RegionSize;
  if (size == 0)
  {
    size = 8;
    while (size < 128 && regionsAt(size) > (std::size_t(1) << 18))
    {
      size *= 2;
    }
  }
  // Tight boxes: the grid holds half-edge regions, clustered in 2^3 blocks.
  const int half = size / 2;
  const bool tight = this->TightBoxes && size >= 4 && size % 2 == 0 &&
    regionsAt(half) <= (std::size_t(1) << 21);
  const int gridSize = tight ? half : size;
  this->TightBoxesActive = tight;
  // Keyed on the scalar array itself (not the image): ParaView re-delivers
  // pieces as new image objects around the same array.
  const vtkMTimeType dataTime = scalars->GetMTime();
  if (!in.GridValid || in.GridScalars != scalars || in.GridDataTime != dataTime ||
    in.GridDims[0] != view.dims.x || in.GridDims[1] != view.dims.y || in.GridDims[2] != view.dims.z ||
    in.GridRegionSize[0] != gridSize || in.GridApron != apron)
  {
    auto t0 = std::chrono::steady_clock::now();
    bvhv::RegionGridConfig config;
    config.regionSize = glm::ivec3(gridSize);
    config.apron = apron;
    in.Skipper.setRegionGrid(bvhv::RegionGrid::build(view, config, smpParallelFor()));
    this->LastRegionGridTime = msSince(t0);
    ++this->RegionGridBuilds;
    in.GridValid = true;
    in.GridScalars = scalars;
    in.GridDataTime = dataTime;
    in.GridDims[0] = view.dims.x;
    in.GridDims[1] = view.dims.y;
    in.GridDims[2] = view.dims.z;
    in.GridRegionSize[0] = in.GridRegionSize[1] = in.GridRegionSize[2] = gridSize;
    in.GridApron = apron;
    in.ActivityKey.clear();
  }
  this->EffectiveRegionSize[0] = this->EffectiveRegionSize[1] = this->EffectiveRegionSize[2] = size;

  // Per TF: activity, then clusters and BVH only when the bits changed.
  bvhv::ActivityParams params;
  std::string key;
  viewProblem = bvhv::rendering::makeActivityParams(this, prop, scalars, params, key);
  if (!viewProblem.empty())
  {
    this->WarnOnce(viewProblem);
    off("off: " + viewProblem);
    return;
  }
  bvhv::ClusteringConfig clustering;
  clustering.method = this->ClusteringMethod == SAT_CUBES ? bvhv::ClusteringMethod::SatCubes
                                                          : bvhv::ClusteringMethod::GreedyBoxes;
  clustering.maxEmptyFraction = this->MaxEmptyFraction;
  clustering.blockFactor = tight ? 2 : 1;
  {
    std::ostringstream k;
    k << key << "|c" << this->ClusteringMethod << "|e" << this->MaxEmptyFraction << "|b"
      << clustering.blockFactor;
    key = k.str();
  }
  if (key != in.ActivityKey)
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
    in.ActivityKey = key;
  }
  const auto& grid = in.Skipper.regionGrid();
  this->NumberOfRegions = static_cast<vtkIdType>(grid.regionCount());
  this->NumberOfActiveRegions = static_cast<vtkIdType>(in.Skipper.activeRegions());
  this->NumberOfClusters = static_cast<vtkIdType>(in.Skipper.boxes().size());
  this->NumberOfBVHNodes = static_cast<vtkIdType>(in.Skipper.bvh().nodes.size());
  this->HostMemoryBytes = static_cast<vtkIdType>(in.Skipper.memoryBytes());

  const double activeFraction =
    double(this->NumberOfActiveRegions) / double(std::max<vtkIdType>(1, this->NumberOfRegions));
  if (activeFraction > this->MaxActiveFraction)
  {
    std::ostringstream s;
    s << "off: " << static_cast<int>(activeFraction * 100.0 + 0.5)
      << "% of the regions are active (more than MaxActiveFraction)";
    off(s.str());
    return;
  }

  // Upload the node array when it changed (or the context did).
  vtkOpenGLRenderWindow* context = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  const auto t0 = std::chrono::steady_clock::now();
  glm::vec3 eye(0.0f);
  const bool viewOrder = bvhv::rendering::viewOrderProbe();
  if (viewOrder)
  {
    eye = bvhv::rendering::eyeInVoxels(ren, vol, input);
  }
  const bvhv::rendering::NodeTextures::Result nodes = in.Textures.update(context,
    in.Skipper.bvh(), in.Skipper.counters().bvhBuilds, bvhv::rendering::nodeLayoutProbe(),
    viewOrder ? &eye : nullptr);
  in.NodeTexture = nodes.texture;
  if (!nodes.texture)
  {
    vtkErrorMacro(<< nodes.error);
    this->GPUMemoryBytes = in.Textures.bytes();
    off("off: the BVH node texture could not be created");
    return;
  }
  if (nodes.uploaded)
  {
    this->GPUMemoryBytes = in.Textures.bytes();
    this->LastUploadTime = msSince(t0);
    ++this->BVHUploads;
  }
  const int layout = nodes.layout;

  for (int a = 0; a < 3; ++a)
  {
    const int d = in.GridDims[a];
    in.TexToVoxel[a] = static_cast<float>(d);
    in.GridMax[a] = static_cast<float>(d - 1);
  }
  in.PadSteps = params.blend == bvhv::BlendMode::Isosurface
    ? static_cast<float>(std::max<std::size_t>(1, params.isoValues.size()))
    : 0.f;
  if (in.SoftwareGL < 0)
  {
    // Software rasterisers run masked code on every step: see vtkBVHVolumeStepFS.glsl.
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = renderer ? renderer : "";
    in.SoftwareGL = (name.find("llvmpipe") != std::string::npos ||
                      name.find("softpipe") != std::string::npos ||
                      name.find("SWR") != std::string::npos)
      ? 1
      : 0;
  }
  const bool requery = this->InLoopRequery < 0 ? in.SoftwareGL == 0 : this->InLoopRequery > 0;
  in.Pass->SetExactPositions(this->ExactSamplePositions);
  in.Pass->SetNodeLayout(layout);
  this->NodeLayoutActive = layout;
  in.Pass->Configure(true, params.blend == bvhv::BlendMode::Isosurface, this->DiagnosticMode,
    this->DiagnosticCounts, requery, this->IntervalsPerQuery);
  this->SkippingActive = true;
  this->SkippingStatus = "on";
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::SetShaderParameters(vtkShaderProgram* program)
{
  vtkInternals& in = *this->Internals;
  if (in.Pass->GetLattice())
  {
    program->SetUniform3f("in_bvhLatScale", in.LatScale);
    program->SetUniform3f("in_bvhLatShift", in.LatShift);
    program->SetUniform3f("in_bvhLatWholeMin", in.LatWholeMin);
    program->SetUniform3f("in_bvhLatWholeMax", in.LatWholeMax);
    program->SetUniform3f("in_bvhLatPieceMin", in.LatPieceMin);
    program->SetUniform3f("in_bvhLatPieceMax", in.LatPieceMax);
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
  const double gap = this->IntervalMergeGap < 0.0 ? 1.0 : this->IntervalMergeGap;
  program->SetUniformf("in_bvhMergeGap", static_cast<float>(gap) + 2.0f * in.PadSteps);
  program->SetUniformf("in_bvhDiagnosticScale", static_cast<float>(this->DiagnosticScale));
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  // The ports accept any vtkDataSet (vtkVolumeMapper's rule, for the CPU
  // mappers), but the GPU ray caster clones every input as vtkImageData and
  // would dereference anything else.
  for (int c = 0; c < this->GetNumberOfInputConnections(0); ++c)
  {
    vtkDataObject* input = this->GetInputDataObject(0, c);
    if (input && !input->IsA("vtkImageData"))
    {
      this->SkippingActive = false;
      this->SkippingStatus = std::string("off: the input is a ") + input->GetClassName();
      vtkErrorMacro(<< "Input " << c << " is a " << input->GetClassName()
                    << "; the GPU ray caster renders vtkImageData only (resample it, e.g. with "
                       "vtkResampleToImage). Nothing rendered.");
      return;
    }
  }
  this->PartitionForTextureLimit(ren);
  // GPURender overwrites this; it stays when the superclass refuses the input.
  this->SkippingActive = false;
  this->SkippingStatus = "off: nothing rendered (VTK refused the input: see its error)";
  this->Superclass::Render(ren, vol);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::PartitionForTextureLimit(vtkRenderer* ren)
{
  vtkOpenGLRenderWindow* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  vtkAlgorithm* producer = this->GetNumberOfInputConnections(0) > 0 ? this->GetInputAlgorithm() : nullptr;
  if (!window || !producer)
  {
    return;
  }
  producer->UpdateInformation();
  vtkInformation* info = this->GetInputInformation(0, 0);
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  }
  vtkInternals& in = *this->Internals;
  if (in.LimitWindow != window || in.MaxTexture3D <= 0)
  {
    GLint queried = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &queried);
    in.LimitWindow = window;
    in.MaxTexture3D = static_cast<int>(queried);
  }
  const int limit = in.MaxTexture3D;
  if (limit <= 0)
  {
    return;
  }
  // Blocks overlap by one voxel; a little headroom keeps each within the limit.
  const int usable = std::max(2, limit - 2);
  unsigned short parts[3] = { 1, 1, 1 };
  bool needed = false;
  for (int a = 0; a < 3; ++a)
  {
    const int n = extent[2 * a + 1] - extent[2 * a] + 1;
    if (n > limit)
    {
      parts[a] = static_cast<unsigned short>((n + usable - 1) / usable);
      needed = true;
    }
  }
  if (needed)
  {
    if (!this->AutoPartitioned || parts[0] != this->AutoPartitions[0] ||
      parts[1] != this->AutoPartitions[1] || parts[2] != this->AutoPartitions[2])
    {
      vtkWarningMacro(<< "The volume (" << extent[1] - extent[0] + 1 << " x "
                      << extent[3] - extent[2] + 1 << " x " << extent[5] - extent[4] + 1
                      << " voxels) exceeds this GPU's 3D texture limit (GL_MAX_3D_TEXTURE_SIZE = "
                      << limit << "): rendering it in " << parts[0] << " x " << parts[1] << " x "
                      << parts[2] << " blocks (SetPartitions), without empty-space skipping.");
      this->SetPartitions(parts[0], parts[1], parts[2]);
      this->AutoPartitioned = true;
      std::copy(parts, parts + 3, this->AutoPartitions);
    }
  }
  else if (this->AutoPartitioned)
  {
    // The input shrank back within the limit: undo our partitions.
    this->SetPartitions(1, 1, 1);
    this->AutoPartitioned = false;
  }
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateLattice()
{
  vtkInternals& in = *this->Internals;
  this->WholeVolumeLatticeActive = false;
  const int* w = this->WholeVolumeExtent;
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (input && w[0] <= w[1] && w[2] <= w[3] && w[4] <= w[5])
  {
    int e[6];
    input->GetExtent(e);
    const bool whole = std::equal(e, e + 6, w);
    const bool inside = e[0] >= w[0] && e[1] <= w[1] && e[2] >= w[2] && e[3] <= w[3] &&
      e[4] >= w[4] && e[5] <= w[5];
    std::string reason;
    if (whole)
    {
      // The input is the whole volume: the stock rays are the whole volume's.
    }
    else if (!inside)
    {
      reason = "the input's extent is not inside WholeVolumeExtent";
    }
    else if (this->GetNumberOfInputConnections(0) != 1)
    {
      reason = "several inputs";
    }
    else if (this->GetNumberOfClippingPlanes() > 0)
    {
      reason = "clipping planes (they move the ray start)";
    }
    else if (this->AutoPartitioned || this->HasPartitionedTexture())
    {
      reason = "a partitioned texture";
    }
    else if (input->GetDirectionMatrix() && !input->GetDirectionMatrix()->IsIdentity())
    {
      reason = "a direction matrix other than the identity";
    }
    else
    {
      double origin[3], spacing[3];
      input->GetOrigin(origin);
      input->GetSpacing(spacing);
      for (int a = 0; a < 3; ++a)
      {
        in.LatScale[a] = static_cast<float>(1.0 / spacing[a]);
        in.LatShift[a] = static_cast<float>(-origin[a] / spacing[a]);
        in.LatWholeMin[a] = static_cast<float>(w[2 * a]);
        in.LatWholeMax[a] = static_cast<float>(w[2 * a + 1]);
        in.LatPieceMin[a] = static_cast<float>(e[2 * a]);
        in.LatPieceMax[a] = static_cast<float>(e[2 * a + 1]);
      }
      this->WholeVolumeLatticeActive = true;
    }
    if (!reason.empty())
    {
      const std::string message = "WholeVolumeExtent is not applied: " + reason +
        "; the piece's rays start on its own box (the image differs from the whole volume's)";
      if (in.Warned.insert(message).second)
      {
        vtkWarningMacro(<< message);
      }
    }
  }
  in.Pass->SetLattice(this->WholeVolumeLatticeActive);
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
  this->Superclass::GPURender(ren, vol);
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

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "RegionSize: " << this->RegionSize << (this->RegionSize ? "" : " (automatic)")
     << "\n";
  os << indent << "ClusteringMethod: "
     << (this->ClusteringMethod == SAT_CUBES ? "SAT_CUBES" : "GREEDY_BOXES") << "\n";
  os << indent << "MaxEmptyFraction: " << this->MaxEmptyFraction << "\n";
  os << indent << "TightBoxes: " << this->TightBoxes << " (active " << this->TightBoxesActive
     << ")\n";
  os << indent << "MaxActiveFraction: " << this->MaxActiveFraction << "\n";
  os << indent << "DiagnosticMode: " << this->DiagnosticMode << "\n";
  os << indent << "InLoopRequery: " << this->InLoopRequery << "\n";
  os << indent << "IntervalsPerQuery: " << this->IntervalsPerQuery << "\n";
  os << indent << "IntervalMergeGap: " << this->IntervalMergeGap << "\n";
  os << indent << "ExactSamplePositions: " << this->ExactSamplePositions << "\n";
  os << indent << "WholeVolumeExtent: " << this->WholeVolumeExtent[0] << " "
     << this->WholeVolumeExtent[1] << " " << this->WholeVolumeExtent[2] << " "
     << this->WholeVolumeExtent[3] << " " << this->WholeVolumeExtent[4] << " "
     << this->WholeVolumeExtent[5] << (this->WholeVolumeLatticeActive ? " (applied)" : "") << "\n";
  os << indent << "DiagnosticScale: " << this->DiagnosticScale << "\n";
  os << indent << "DiagnosticCounts: " << this->DiagnosticCounts << "\n";
  os << indent << "SkippingActive: " << this->SkippingActive << "\n";
  os << indent << "SkippingStatus: " << this->SkippingStatus << "\n";
  os << indent << "EffectiveRegionSize: " << this->EffectiveRegionSize[0] << " "
     << this->EffectiveRegionSize[1] << " " << this->EffectiveRegionSize[2] << "\n";
  os << indent << "NumberOfRegions: " << this->NumberOfRegions << "\n";
  os << indent << "NumberOfActiveRegions: " << this->NumberOfActiveRegions << "\n";
  os << indent << "NumberOfClusters: " << this->NumberOfClusters << "\n";
  os << indent << "NumberOfBVHNodes: " << this->NumberOfBVHNodes << "\n";
  os << indent << "LastRegionGridTime: " << this->LastRegionGridTime << " ms\n";
  os << indent << "LastActivityTime: " << this->LastActivityTime << " ms\n";
  os << indent << "LastClusteringTime: " << this->LastClusteringTime << " ms\n";
  os << indent << "LastBVHBuildTime: " << this->LastBVHBuildTime << " ms\n";
  os << indent << "LastUploadTime: " << this->LastUploadTime << " ms\n";
  os << indent << "RegionGridBuilds: " << this->RegionGridBuilds << "\n";
  os << indent << "ActivityPasses: " << this->ActivityPasses << "\n";
  os << indent << "ClusteringPasses: " << this->ClusteringPasses << "\n";
  os << indent << "BVHBuilds: " << this->BVHBuilds << "\n";
  os << indent << "BVHUploads: " << this->BVHUploads << "\n";
  os << indent << "HostMemoryBytes: " << this->HostMemoryBytes << "\n";
  os << indent << "GPUMemoryBytes: " << this->GPUMemoryBytes << "\n";
}
