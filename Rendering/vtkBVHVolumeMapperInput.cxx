// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeMapper: what input it takes. The GPU ray caster renders
// vtkImageData and (VTK 9.1+) vtkRectilinearGrid, both skipped over (a
// rectilinear grid in its coordinates: vtkBVHVolumeRectilinear.h); the paths
// skipping does not cover (several inputs, label-map masks, 2D transfer
// functions, slice blending, partitioned textures) render as the stock
// mapper; a volume past the GPU's 3D texture limit is split into blocks
// (SetPartitions), without skipping. A mapper shared by several vtkVolumes
// keeps one 3D texture (KeepVolumeTexture).
#include "vtkBVHVolumeMapper.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDataArray.h"
#include "vtkInformation.h"
#include "vtkMultiVolume.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeInputHelper.h"
#include "vtkVolumeProperty.h"
#include "vtkVolumeTexture.h"

#include <algorithm>
#include <string>

//------------------------------------------------------------------------------
bool vtkBVHVolumeMapper::InputsAreSupported()
{
  // The ports accept any vtkDataSet (vtkVolumeMapper's rule, for the CPU
  // mappers), but the GPU ray caster renders vtkImageData and
  // vtkRectilinearGrid only and dereferences anything else (a vtkPolyData
  // crashes the stock mapper).
  for (int c = 0; c < this->GetNumberOfInputConnections(0); ++c)
  {
    vtkDataObject* input = this->GetInputDataObject(0, c);
    if (input && !input->IsA("vtkImageData") && !input->IsA("vtkRectilinearGrid"))
    {
      this->SkippingActive = false;
      this->SkippingStatus = std::string("off: the input is a ") + input->GetClassName();
      vtkErrorMacro(<< "Input " << c << " is a " << input->GetClassName()
                    << "; the GPU ray caster renders vtkImageData and vtkRectilinearGrid only "
                       "(resample it, e.g. with vtkResampleToImage). Nothing rendered.");
      return false;
    }
  }
  return true;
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
void vtkBVHVolumeMapper::PartitionForTextureLimit(int limit)
{
  vtkAlgorithm* producer = this->GetNumberOfInputConnections(0) > 0 ? this->GetInputAlgorithm() : nullptr;
  if (!producer || limit <= 0)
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
// VTK 9.1/9.2's UpdateInputs makes a new vtkVolumeInputHelper, with a new
// vtkVolumeTexture, whenever the helper's volume is not the one being drawn:
// a mapper shared by several vtkVolumes uploads the whole 3D texture again for
// every volume it draws, every frame (LoadVolume on each draw, seen in gdb).
// What the helper holds depends on the input (the same for every volume of
// this mapper), on the interpolation type (the texture's filter: UpdateVolume
// changes it only for a property modified since its last call), on
// IndependentComponents (its ComponentMode, set only with a new texture) and
// on the transfer functions (its tables). So when the helper's own texture
// filter and component mode are what the volume about to be drawn needs, and
// both use 1D transfer functions, the helper is handed the new volume and
// told to rebuild its tables from that volume's property. Everything compared
// is read from the helper, so a render VTK leaves early cannot mislead it.
void vtkBVHVolumeMapper::KeepVolumeTexture(vtkVolume* vol)
{
  auto it = this->AssembledInputs.find(0);
  if (it == this->AssembledInputs.end())
  {
    return;
  }
  vtkVolumeInputHelper& helper = it->second;
  vtkVolumeProperty* prop = vol ? vol->GetProperty() : nullptr;
  vtkVolumeTexture* texture = helper.Texture;
  vtkDataArray* loaded = texture ? texture->GetLoadedScalars() : nullptr;
  if (!prop || !loaded || helper.Volume == vol || this->AssembledInputs.size() != 1 ||
    this->GetNumberOfInputConnections(0) != 1 || vtkMultiVolume::SafeDownCast(vol))
  {
    return;
  }
  const int comps = loaded->GetNumberOfComponents();
  int mode = vtkVolumeInputHelper::INVALID;
  if (prop->GetIndependentComponents())
  {
    mode = vtkVolumeInputHelper::INDEPENDENT;
  }
  else if (comps == 1 || comps == 2)
  {
    mode = vtkVolumeInputHelper::LA;
  }
  else if (comps == 4)
  {
    mode = vtkVolumeInputHelper::RGBA;
  }
  const int interpolation = prop->GetInterpolationType();
  const int filter = interpolation == VTK_LINEAR_INTERPOLATION ? vtkTextureObject::Linear
    : interpolation == VTK_NEAREST_INTERPOLATION                ? vtkTextureObject::Nearest
                                                                : -1;
  if (mode != vtkVolumeInputHelper::INVALID && mode == helper.ComponentMode && filter >= 0 &&
    filter == texture->InterpolationType &&
    prop->GetTransferFunctionMode() == vtkVolumeProperty::TF_1D && !helper.TransferFunctions2D)
  {
    helper.Volume = vol; // a pointer VTK compares only: the old one may be gone
    helper.ForceTransferInit();
  }
}
