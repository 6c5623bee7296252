// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeRepresentation.h"

#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeObjectFactory.h"
#include "vtkCellData.h"
#include "vtkCellDataToPointData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkImageMagnitude.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPointData.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointDataToCellData.h"
#include "vtkRenderWindow.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkBVHVolumeRepresentation);

namespace
{
// vtkSmartVolumeMapper's InteractiveUpdateRate: at or above this desired
// update rate a render is interactive.
constexpr double InteractiveUpdateRate = 1.0;

// The magnitude of `image`'s array `name` exactly as vtkSmartVolumeMapper
// computes it for its GPU mapper (ComputeMagnitudePointData /
// ComputeMagnitudeCellData): vtkImageMagnitude over point data; cell data
// goes to points and back. Null if the array is not found.
vtkSmartPointer<vtkDataArray> vectorMagnitude(vtkImageData* image, const char* name, bool cells)
{
  vtkNew<vtkImageData> temp;
  temp->ShallowCopy(image);
  if (cells)
  {
    temp->GetCellData()->SetActiveAttribute(name, vtkDataSetAttributes::SCALARS);
    vtkNew<vtkCellDataToPointData> toPoints;
    toPoints->SetInputData(temp);
    toPoints->Update();
    temp->ShallowCopy(toPoints->GetOutput());
  }
  if (temp->GetPointData()->SetActiveAttribute(name, vtkDataSetAttributes::SCALARS) < 0)
  {
    return nullptr;
  }
  vtkNew<vtkImageMagnitude> magnitude;
  magnitude->SetInputData(temp);
  magnitude->Update();
  if (!cells)
  {
    return magnitude->GetOutput()->GetPointData()->GetArray("Magnitude");
  }
  vtkNew<vtkPointDataToCellData> toCells;
  toCells->SetInputConnection(magnitude->GetOutputPort());
  toCells->Update();
  return toCells->GetOutput()->GetCellData()->GetArray("Magnitude");
}

// BVHV_OVERRIDE_GPU_MAPPER=1 in the environment of a process that loads the
// plugin (paraview, pvpython, pvbatch, pvserver): ParaView's own "Volume"
// representation renders with vtkBVHVolumeMapper too. Its
// vtkMultiBlockVolumeMapper makes a vtkSmartVolumeMapper per image or
// partition, whose GPU mappers come from vtkGPUVolumeRayCastMapper::New()
// (vtkBVHVolumeObjectFactory). This TU is the one the plugin's registration
// references (the module is static), so the initializer is linked in.
struct OverrideFromEnvironment
{
  OverrideFromEnvironment()
  {
    const char* value = std::getenv("BVHV_OVERRIDE_GPU_MAPPER");
    if (value && value[0] && std::strcmp(value, "0") != 0)
    {
      vtkBVHVolumeObjectFactory::InstallOverride();
      std::cerr << "BVHVolumePlugin: BVHV_OVERRIDE_GPU_MAPPER=" << value
                << ": ParaView's Volume representation renders with vtkBVHVolumeMapper\n";
    }
  }
} overrideFromEnvironment;

// The colour array: its name (null if none) and whether it is cell data.
const char* colorArray(vtkInformation* info, bool& cells)
{
  cells = false;
  if (!info || !info->Has(vtkDataObject::FIELD_NAME()))
  {
    return nullptr;
  }
  cells = info->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
    info->Get(vtkDataObject::FIELD_ASSOCIATION()) == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  return info->Get(vtkDataObject::FIELD_NAME());
}
}

//------------------------------------------------------------------------------
vtkBVHVolumeRepresentation::vtkBVHVolumeRepresentation()
{
  vtkNew<vtkBVHVolumeMapper> mapper;
  // What vtkMultiBlockVolumeMapper/vtkSmartVolumeMapper do to their GPU ray
  // caster, so that "BVH Volume" and "Volume" take the same samples.
  mapper->UseJitteringOn();
  mapper->LockSampleDistanceToInputSpacingOn();
  mapper->AutoAdjustSampleDistancesOff();
  mapper->AddObserver(vtkCommand::VolumeMapperRenderStartEvent, this,
    &vtkBVHVolumeRepresentation::OnMapperRenderStart);
  mapper->AddObserver(
    vtkCommand::VolumeMapperRenderEndEvent, this, &vtkBVHVolumeRepresentation::OnMapperRenderEnd);
  this->VolumeMapper = mapper;
}

//------------------------------------------------------------------------------
vtkBVHVolumeRepresentation::~vtkBVHVolumeRepresentation()
{
  if (this->VolumeMapper)
  {
    this->VolumeMapper->RemoveObservers(vtkCommand::VolumeMapperRenderStartEvent);
    this->VolumeMapper->RemoveObservers(vtkCommand::VolumeMapperRenderEndEvent);
  }
}

//------------------------------------------------------------------------------
vtkBVHVolumeMapper* vtkBVHVolumeRepresentation::GetBVHMapper()
{
  return vtkBVHVolumeMapper::SafeDownCast(this->VolumeMapper);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  this->ApplyVectorMode();

  // vtkSmartVolumeMapper's default sample distance: half the mean spacing.
  // (With the distance locked to the input spacing the mapper derives its
  // own from the spacing and extent; this only keeps the two paths equal.)
  if (auto image = vtkImageData::SafeDownCast(this->Cache))
  {
    double spacing[3];
    image->GetSpacing(spacing);
    const float distance = static_cast<float>((spacing[0] + spacing[1] + spacing[2]) / 6.0);
    auto mapper = this->GetBVHMapper();
    if (mapper && distance > 0.0f)
    {
      mapper->SetSampleDistance(distance);
    }
    if (mapper)
    {
      // A piece of a distributed volume: the rays follow the whole volume's
      // sample lattice, each sample taken by one rank (vtkBVHVolumeMapper's
      // WholeVolumeExtent), so N ranks composite the 1-rank image. Off when
      // the piece is the whole volume (1 rank: the stock rays).
      int extent[6];
      image->GetExtent(extent);
      const int* whole = this->WholeExtent;
      const bool distributed = whole[0] <= whole[1] && whole[2] <= whole[3] &&
        whole[4] <= whole[5] && !std::equal(extent, extent + 6, whole);
      const int none[6] = { 0, -1, 0, -1, 0, -1 };
      mapper->SetWholeVolumeExtent(distributed && this->WholeVolumeLattice ? whole : none);
    }
  }
}

//------------------------------------------------------------------------------
int vtkBVHVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const int ok = this->Superclass::RequestData(request, inputVector, outputVector);
  this->MagnitudeSourceArray.clear();
  this->MagnitudeArrayName.clear();
  bool cells = false;
  const char* name = colorArray(this->GetInputArrayInformation(0), cells);
  auto image = vtkImageData::SafeDownCast(this->Cache);
  if (!ok || !image || !name || !name[0])
  {
    return ok;
  }
  vtkDataSetAttributes* attributes =
    image->GetAttributes(cells ? vtkDataObject::CELL : vtkDataObject::POINT);
  vtkDataArray* array = attributes->GetArray(name);
  if (!array || array->GetNumberOfComponents() < 2)
  {
    return ok;
  }
  // Computed whatever the vector mode is now: the mode is a colour-map
  // setting and changes without a new RequestData. The cache is this
  // representation's shallow copy; the input is untouched.
  vtkSmartPointer<vtkDataArray> magnitude = vectorMagnitude(image, name, cells);
  if (!magnitude)
  {
    vtkErrorMacro("BVH Volume: could not compute the magnitude of '" << name << "'");
    return ok;
  }
  this->MagnitudeSourceArray = name;
  this->MagnitudeArrayName = std::string(name) + " Magnitude (BVH Volume)";
  magnitude->SetName(this->MagnitudeArrayName.c_str());
  attributes->AddArray(magnitude);
  this->DataSize = image->GetActualMemorySize();
  return ok;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::ApplyVectorMode()
{
  vtkVolumeProperty* property = this->Property;
  vtkColorTransferFunction* color = property ? property->GetRGBTransferFunction(0) : nullptr;
  auto mapper = this->GetBVHMapper();
  bool cells = false;
  const char* name = colorArray(this->GetInputArrayInformation(0), cells);
  if (!color || !mapper || !name)
  {
    return;
  }
  // vtkImageVolumeRepresentation's choice: dependent components always
  // render as COMPONENT 0; vtkSmartVolumeMapper::SetVectorMode clamps the
  // mode to [-1, 1], so RGBCOLORS is COMPONENT.
  const bool independent = property->GetIndependentComponents() != 0;
  const int mode = independent ? color->GetVectorMode() : vtkScalarsToColors::COMPONENT;
  const int component = independent ? std::max(0, std::min(color->GetVectorComponent(), 3)) : 0;
  if (mode == vtkScalarsToColors::MAGNITUDE)
  {
    if (!this->MagnitudeArrayName.empty() && this->MagnitudeSourceArray == name)
    {
      mapper->SelectScalarArray(this->MagnitudeArrayName.c_str());
    }
    return;
  }
  int components = 1;
  if (auto image = vtkImageData::SafeDownCast(mapper->GetInput()))
  {
    vtkDataSetAttributes* attributes =
      image->GetAttributes(cells ? vtkDataObject::CELL : vtkDataObject::POINT);
    if (vtkDataArray* array = attributes->GetArray(name))
    {
      components = array->GetNumberOfComponents();
    }
  }
  // As vtkSmartVolumeMapper::SetupVectorMode (COMPONENT): the first
  // functions on the chosen component, which alone has weight.
  if (property->GetRGBTransferFunction(component) != color)
  {
    property->SetColor(component, color);
  }
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  if (opacity && property->GetScalarOpacity(component) != opacity)
  {
    property->SetScalarOpacity(component, opacity);
  }
  for (int i = 0; i < components; ++i)
  {
    const double weight = i == component ? 1.0 : 0.0;
    if (property->GetComponentWeight(i) != weight)
    {
      property->SetComponentWeight(i, weight);
    }
  }
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::OnMapperRenderStart()
{
  bool interactive = false;
  if (auto view = vtkPVRenderView::SafeDownCast(this->GetView()))
  {
    if (vtkRenderWindow* window = view->GetRenderWindow())
    {
      interactive = window->GetDesiredUpdateRate() >= InteractiveUpdateRate;
    }
  }
  auto mapper = this->GetBVHMapper();
  if (mapper && mapper->GetAutoAdjustSampleDistances() != (interactive ? 1 : 0))
  {
    mapper->SetAutoAdjustSampleDistances(interactive ? 1 : 0);
  }
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::OnMapperRenderEnd()
{
  ++this->NumberOfRenders;
  if (this->PrintStatistics && this->GetBVHMapper())
  {
    std::cout << this->StatisticsLine() << std::endl;
  }
}

//------------------------------------------------------------------------------
namespace
{
// The figures gathered per rank, in this order.
enum StatisticsSlots
{
  S_EXTENT = 0, // 6 values
  S_SKIPPING = 6,
  S_REGIONS,
  S_ACTIVE,
  S_CLUSTERS,
  S_NODES,
  S_REGION_SIZE, // 3 values
  S_ACTIVITY_MS = S_REGION_SIZE + 3,
  S_CLUSTERING_MS,
  S_BVH_MS,
  S_RENDERS,
  S_COUNT
};

void FillStatistics(vtkBVHVolumeMapper* mapper, vtkIdType renders, double* values)
{
  std::fill(values, values + S_COUNT, 0.0);
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  if (auto image = mapper ? vtkImageData::SafeDownCast(mapper->GetInput()) : nullptr)
  {
    image->GetExtent(extent);
  }
  std::copy(extent, extent + 6, values + S_EXTENT);
  values[S_RENDERS] = static_cast<double>(renders);
  if (!mapper)
  {
    return;
  }
  values[S_SKIPPING] = mapper->GetSkippingActive() ? 1.0 : 0.0;
  values[S_REGIONS] = static_cast<double>(mapper->GetNumberOfRegions());
  values[S_ACTIVE] = static_cast<double>(mapper->GetNumberOfActiveRegions());
  values[S_CLUSTERS] = static_cast<double>(mapper->GetNumberOfClusters());
  values[S_NODES] = static_cast<double>(mapper->GetNumberOfBVHNodes());
  const int* rs = mapper->GetEffectiveRegionSize();
  std::copy(rs, rs + 3, values + S_REGION_SIZE);
  values[S_ACTIVITY_MS] = mapper->GetLastActivityTime();
  values[S_CLUSTERING_MS] = mapper->GetLastClusteringTime();
  values[S_BVH_MS] = mapper->GetLastBVHBuildTime();
}

std::string FormatStatistics(int rank, int ranks, const double* v)
{
  std::ostringstream line;
  const auto i = [v](int slot) { return static_cast<long long>(v[slot]); };
  line << "[BVHVolume rank " << rank << "/" << ranks << "] renders " << i(S_RENDERS) << " extent "
       << i(S_EXTENT) << "-" << i(S_EXTENT + 1) << "," << i(S_EXTENT + 2) << "-"
       << i(S_EXTENT + 3) << "," << i(S_EXTENT + 4) << "-" << i(S_EXTENT + 5) << " skipping "
       << (v[S_SKIPPING] != 0.0 ? "on" : "off") << " region " << i(S_REGION_SIZE) << "x"
       << i(S_REGION_SIZE + 1) << "x" << i(S_REGION_SIZE + 2) << " regions " << i(S_REGIONS)
       << " active " << i(S_ACTIVE) << " clusters " << i(S_CLUSTERS) << " nodes " << i(S_NODES)
       << " rebuild_ms " << (v[S_ACTIVITY_MS] + v[S_CLUSTERING_MS] + v[S_BVH_MS])
       << " (activity " << v[S_ACTIVITY_MS] << " + clustering " << v[S_CLUSTERING_MS]
       << " + bvh " << v[S_BVH_MS] << ")";
  return line.str();
}

void RankAndSize(int& rank, int& ranks)
{
  rank = 0;
  ranks = 1;
  if (auto controller = vtkMultiProcessController::GetGlobalController())
  {
    rank = controller->GetLocalProcessId();
    ranks = controller->GetNumberOfProcesses();
  }
}
}

//------------------------------------------------------------------------------
std::string vtkBVHVolumeRepresentation::StatisticsLine()
{
  double values[S_COUNT];
  FillStatistics(this->GetBVHMapper(), this->NumberOfRenders, values);
  int rank, ranks;
  RankAndSize(rank, ranks);
  std::string line = FormatStatistics(rank, ranks, values);
  if (auto mapper = this->GetBVHMapper())
  {
    line += std::string(" status '") + mapper->GetSkippingStatus() + "'";
  }
  return line;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::GatherStatistics()
{
  double local[S_COUNT];
  FillStatistics(this->GetBVHMapper(), this->NumberOfRenders, local);
  int rank, ranks;
  RankAndSize(rank, ranks);
  std::vector<double> all(static_cast<size_t>(S_COUNT) * ranks, 0.0);
  auto controller = vtkMultiProcessController::GetGlobalController();
  if (controller && ranks > 1)
  {
    controller->Gather(local, all.data(), S_COUNT, 0);
  }
  else
  {
    std::copy(local, local + S_COUNT, all.begin());
  }
  this->AllRanksStatistics.clear();
  if (rank == 0)
  {
    for (int r = 0; r < ranks; ++r)
    {
      this->AllRanksStatistics += FormatStatistics(r, ranks, all.data() + r * S_COUNT) + "\n";
    }
  }
}

//------------------------------------------------------------------------------
// Settings.
#define BVHV_FORWARD(type, name)                                                                   \
  void vtkBVHVolumeRepresentation::Set##name(type value)                                           \
  {                                                                                                \
    if (auto mapper = this->GetBVHMapper())                                                        \
    {                                                                                              \
      mapper->Set##name(value);                                                                    \
    }                                                                                              \
  }                                                                                                \
  type vtkBVHVolumeRepresentation::Get##name()                                                     \
  {                                                                                                \
    auto mapper = this->GetBVHMapper();                                                            \
    return mapper ? static_cast<type>(mapper->Get##name()) : type();                               \
  }

BVHV_FORWARD(bool, EmptySpaceSkipping)
BVHV_FORWARD(int, RegionSize)
BVHV_FORWARD(int, ClusteringMethod)
BVHV_FORWARD(double, MaxEmptyFraction)
BVHV_FORWARD(bool, TightBoxes)
BVHV_FORWARD(bool, RegionSizeByCost)
BVHV_FORWARD(double, CostModelNodeWeight)
BVHV_FORWARD(double, MaxActiveFraction)
BVHV_FORWARD(int, DiagnosticMode)
BVHV_FORWARD(double, DiagnosticScale)
BVHV_FORWARD(int, InLoopRequery)
BVHV_FORWARD(int, IntervalsPerQuery)
BVHV_FORWARD(int, Threading)
#undef BVHV_FORWARD

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::SetRequestedRenderMode(int)
{
  // One GPU ray caster: nothing to choose.
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::SetGlobalIlluminationReach(float reach)
{
  if (auto mapper = this->GetBVHMapper())
  {
    mapper->SetGlobalIlluminationReach(reach);
  }
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::SetVolumetricScatteringBlending(float blending)
{
  if (auto mapper = this->GetBVHMapper())
  {
    mapper->SetVolumetricScatteringBlending(blending);
  }
}

//------------------------------------------------------------------------------
// Statistics.
#define BVHV_STAT(type, name)                                                                      \
  type vtkBVHVolumeRepresentation::Get##name()                                                     \
  {                                                                                                \
    auto mapper = this->GetBVHMapper();                                                            \
    return mapper ? static_cast<type>(mapper->Get##name()) : type();                               \
  }

BVHV_STAT(int, SkippingActive)
BVHV_STAT(vtkIdType, NumberOfRegions)
BVHV_STAT(vtkIdType, NumberOfActiveRegions)
BVHV_STAT(vtkIdType, NumberOfClusters)
BVHV_STAT(vtkIdType, NumberOfBVHNodes)
BVHV_STAT(double, LastRegionGridTime)
BVHV_STAT(double, LastActivityTime)
BVHV_STAT(double, LastClusteringTime)
BVHV_STAT(double, LastBVHBuildTime)
BVHV_STAT(double, LastUploadTime)
BVHV_STAT(vtkIdType, RegionGridBuilds)
BVHV_STAT(vtkIdType, ActivityPasses)
BVHV_STAT(vtkIdType, ClusteringPasses)
BVHV_STAT(vtkIdType, BVHBuilds)
#undef BVHV_STAT

//------------------------------------------------------------------------------
const char* vtkBVHVolumeRepresentation::GetSkippingStatus()
{
  auto mapper = this->GetBVHMapper();
  return mapper ? mapper->GetSkippingStatus() : "";
}

//------------------------------------------------------------------------------
const char* vtkBVHVolumeRepresentation::GetThreadingDescription()
{
  auto mapper = this->GetBVHMapper();
  return mapper ? mapper->GetThreadingDescription() : "";
}

//------------------------------------------------------------------------------
int* vtkBVHVolumeRepresentation::GetEffectiveRegionSize()
{
  if (auto mapper = this->GetBVHMapper())
  {
    mapper->GetEffectiveRegionSize(this->EffectiveRegionSize);
  }
  return this->EffectiveRegionSize;
}

//------------------------------------------------------------------------------
double vtkBVHVolumeRepresentation::GetLastRebuildTime()
{
  auto mapper = this->GetBVHMapper();
  return mapper ? mapper->GetLastActivityTime() + mapper->GetLastClusteringTime() +
      mapper->GetLastBVHBuildTime()
                : 0.0;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PrintStatistics: " << this->PrintStatistics << "\n";
  os << indent << "NumberOfRenders: " << this->NumberOfRenders << "\n";
  if (auto mapper = this->GetBVHMapper())
  {
    os << indent << "BVHMapper:\n";
    mapper->PrintSelf(os, indent.GetNextIndent());
  }
}
