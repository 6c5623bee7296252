// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeActivity.h"

#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRectilinearGrid.h"
#include "vtkVolumeProperty.h"

#include "OpacityTable.h"

#include <sstream>

namespace bvhv
{
namespace rendering
{

namespace
{
// VTK's tables have at least this many entries (vtkOpenGLVolumeLookupTable).
constexpr int kTableEntries = 1024;

OpacityTable tableFor(vtkPiecewiseFunction* f, const double range[2])
{
  std::vector<std::pair<double, double>> points;
  if (!f || f->GetSize() < 1)
  {
    // vtkVolumeInputHelper adds (min, 0) and (max, 0.5) to an empty function.
    points = { { range[0], 0.0 }, { range[1], 0.5 } };
  }
  else
  {
    for (int i = 0; i < f->GetSize(); ++i)
    {
      double node[4];
      f->GetNodeValue(i, node);
      points.emplace_back(node[0], node[1]);
    }
  }
  const bool clamp = !f || f->GetClamping() != 0;
  return conservativeTable(points, clamp, range[0], range[1], kTableEntries);
}
} // namespace

std::string makeVolumeView(
  vtkDataSet* input, vtkDataArray* scalars, int cellFlag, VolumeView& view)
{
  switch (scalars->GetDataType())
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      view.type = ScalarType::Int8;
      break;
    case VTK_UNSIGNED_CHAR:
      view.type = ScalarType::UInt8;
      break;
    case VTK_SHORT:
      view.type = ScalarType::Int16;
      break;
    case VTK_UNSIGNED_SHORT:
      view.type = ScalarType::UInt16;
      break;
    case VTK_INT:
      view.type = ScalarType::Int32;
      break;
    case VTK_UNSIGNED_INT:
      view.type = ScalarType::UInt32;
      break;
    case VTK_FLOAT:
      view.type = ScalarType::Float32;
      break;
    case VTK_DOUBLE:
      view.type = ScalarType::Float64;
      break;
    default:
      return std::string("scalar type ") + scalars->GetDataTypeAsString() + " is not covered";
  }
  const int components = scalars->GetNumberOfComponents();
  if (components < 1 || components > kMaxComponents)
  {
    return std::to_string(components) + " components are not covered (1 to 4 are)";
  }
  int dims[3] = { 0, 0, 0 };
  if (vtkImageData* image = vtkImageData::SafeDownCast(input))
  {
    image->GetDimensions(dims);
  }
  else if (vtkRectilinearGrid* grid = vtkRectilinearGrid::SafeDownCast(input))
  {
    grid->GetDimensions(dims);
  }
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = cellFlag ? std::max(dims[a] - 1, 1) : dims[a];
    if (dims[a] < 1)
    {
      return "the input extent is empty";
    }
  }
  const vtkIdType expected = vtkIdType(dims[0]) * dims[1] * dims[2];
  if (scalars->GetNumberOfTuples() != expected)
  {
    return "the scalars do not match the input extent";
  }
  view.data = scalars->GetVoidPointer(0);
  view.dims = glm::ivec3(dims[0], dims[1], dims[2]);
  view.components = components;
  view.offset = glm::ivec3(0);
  return std::string();
}

bool needsGradients(vtkVolumeProperty* property, int components)
{
  const int n = property->GetIndependentComponents() ? components : 1;
  for (int c = 0; c < n; ++c)
  {
    if (property->GetShade(c) || property->HasGradientOpacity(c))
    {
      return true;
    }
  }
  return false;
}

namespace
{
/// VTK's blend mode as ActivityParams' (false: not covered).
bool blendOf(int vtkBlend, BlendMode& blend)
{
  switch (vtkBlend)
  {
    case vtkVolumeMapper::COMPOSITE_BLEND:
      blend = BlendMode::Composite;
      return true;
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
      blend = BlendMode::MaximumIntensity;
      return true;
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      blend = BlendMode::MinimumIntensity;
      return true;
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      blend = BlendMode::AverageIntensity;
      return true;
    case vtkVolumeMapper::ADDITIVE_BLEND:
      blend = BlendMode::Additive;
      return true;
    case vtkVolumeMapper::ISOSURFACE_BLEND:
      blend = BlendMode::Isosurface;
      return true;
    default:
      return false;
  }
}

/// One ComponentTransfer per opacity table the shader reads (its range;
/// the table itself is filled by fillOpacityTables), each added to `k`.
void addTransfers(vtkVolumeProperty* property, vtkDataArray* scalars, bool nativeRange,
  ActivityParams& params, std::ostringstream& k)
{
  const int components = scalars->GetNumberOfComponents();
  const bool independent = property->GetIndependentComponents() != 0;
  const int tables = independent ? components : 1;
  // Independent components of weight 0 add nothing where VTK's shader sums
  // the components' colours and opacities times their weights (composite,
  // maximum, minimum, additive): they make no region active, unless every
  // component has weight 0 (then all are kept: conservative). Not for the
  // average (its per-component sample counts) nor the isosurface.
  const bool weighted = independent && components > 1 &&
    (params.blend == BlendMode::Composite || params.blend == BlendMode::MaximumIntensity ||
      params.blend == BlendMode::MinimumIntensity || params.blend == BlendMode::Additive);
  bool anyWeight = false;
  for (int t = 0; weighted && t < tables; ++t)
  {
    anyWeight = anyWeight || property->GetComponentWeight(t) != 0.0;
  }
  for (int t = 0; t < tables; ++t)
  {
    const int component = independent ? t : components - 1;
    if (weighted && anyWeight && property->GetComponentWeight(t) == 0.0)
    {
      k << "|w" << t << ":0";
      continue;
    }
    vtkPiecewiseFunction* f = property->GetScalarOpacity(t);
    double range[2];
    if (nativeRange && f && f->GetSize() > 0)
    {
      f->GetRange(range);
    }
    else
    {
      scalars->GetRange(range, component);
    }
    // The table itself is built by fillOpacityTables, only when the key changed.
    ComponentTransfer transfer;
    transfer.component = component;
    transfer.opacity.rangeMin = range[0];
    transfer.opacity.rangeMax = range[1];
    params.transfers.push_back(std::move(transfer));
    k << "|t" << t << ":" << f << ":" << (f ? f->GetMTime() : 0) << ":" << range[0] << ","
      << range[1];
  }
}
} // namespace

std::string makeActivityParams(vtkGPUVolumeRayCastMapper* mapper, vtkVolumeProperty* property,
  vtkDataArray* scalars, ActivityParams& params, std::string& key)
{
  std::ostringstream k;
  k.precision(17);
  const int blend = mapper->GetBlendMode();
  if (!blendOf(blend, params.blend))
  {
    return "blend mode " + std::to_string(blend) + " is not covered";
  }
  k << "b" << blend;

  const int components = scalars->GetNumberOfComponents();
  const bool independent = property->GetIndependentComponents() != 0;
  if (!independent && components != 1 && components != 2 && components != 4)
  {
    return "dependent components need 2 (LA) or 4 (RGBA) components";
  }
  const bool nativeRange = mapper->GetScalarOpacityRangeType() == vtkGPUVolumeRayCastMapper::NATIVE;
  k << "|s" << scalars << ":" << scalars->GetMTime() << "|r" << nativeRange;
  addTransfers(property, scalars, nativeRange, params, k);

  if (params.blend == BlendMode::Isosurface)
  {
    vtkContourValues* values = property->GetIsoSurfaceValues();
    params.isoComponent = 0;
    k << "|i";
    for (int i = 0; values && i < values->GetNumberOfContours(); ++i)
    {
      params.isoValues.push_back(values->GetValue(i));
      k << values->GetValue(i) << ",";
    }
  }
  if (params.blend == BlendMode::AverageIntensity)
  {
    double* range = mapper->GetAverageIPScalarRange();
    params.averageLo = range[0];
    params.averageHi = range[1];
    k << "|a" << range[0] << "," << range[1];
  }
  key = k.str();
  return std::string();
}

void fillOpacityTables(vtkVolumeProperty* property, ActivityParams& params)
{
  // Independent: one function per component; dependent: function 0.
  const bool independent = property->GetIndependentComponents() != 0;
  for (ComponentTransfer& transfer : params.transfers)
  {
    OpacityTable& table = transfer.opacity;
    const double range[2] = { table.rangeMin, table.rangeMax };
    table = tableFor(property->GetScalarOpacity(independent ? transfer.component : 0), range);
  }
}

} // namespace rendering
} // namespace bvhv
