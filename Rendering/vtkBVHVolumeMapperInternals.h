// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeMapper's state (private to the module): what the region grid
// was built from, the skipper and its owners, the node textures, the
// uniforms, the shader pass. vtkBVHVolumeMapper.cxx brings it up to date
// per edit (grid, activity, clusters, BVH upload); vtkBVHVolumeMapperRender.cxx
// uses it per frame.
#ifndef vtkBVHVolumeMapperInternals_h
#define vtkBVHVolumeMapperInternals_h

#include "vtkBVHVolumeMapper.h"

#include "vtkBVHVolumeCostModel.h"
#include "vtkBVHVolumeCoverage.h"
#include "vtkBVHVolumeLattice.h"
#include "vtkBVHVolumeNodeTextures.h"
#include "vtkBVHVolumeRectilinear.h"
#include "vtkBVHVolumeShaderPass.h"
#include "vtkBVHVolumeThreads.h"

#include "vtkNew.h"
#include "vtkVolume.h"
#include "vtkWeakPointer.h"

#include "EmptySpaceSkipper.h"

#include <map>
#include <set>
#include <string>

class vtkDataArray;
class vtkTextureObject;
class vtkWindow;

namespace bvhv::rendering
{
/// Why skipping is off where the GL did not compile the skipping shader.
inline const std::string shaderFailure =
  "the skipping ray-cast shader did not compile on this GL (VTK's error above has the log)";
}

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
  /// This frame's region size came from the cost model (its estimates are
  /// the size's), so its skip-or-not rule applies.
  bool SizeByCost = false;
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
  // The leaves' screen coverage (this frame's camera and viewport) and
  // whether this frame's shader reads it.
  bvhv::rendering::Coverage Coverage;
  bool CoverageFailed = false; // the texture could not be made: left out from then on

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

#endif
