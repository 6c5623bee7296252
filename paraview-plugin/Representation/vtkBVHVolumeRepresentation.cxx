// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeRepresentation.h"

#include "vtkBVHMultiBlockVolumeMapper.h"
#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeObjectFactory.h"
#include "vtkCellData.h"
#include "vtkCellDataToPointData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkImageMagnitude.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPointData.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointDataToCellData.h"
#include "vtkRenderWindow.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkSmartVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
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
      // One write, so that the lines of several ranks do not interleave.
      const std::string line = std::string("BVHVolumePlugin: BVHV_OVERRIDE_GPU_MAPPER=") +
        value + ": ParaView's Volume representation renders with vtkBVHVolumeMapper\n";
      std::cerr << line << std::flush;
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
  this->ImageMapper = mapper;
  // Partitions: ParaView's multi-block path, each partition's GPU mapper a
  // vtkBVHVolumeMapper with the image mapper's skipping settings.
  this->PartitionMapper = vtkSmartPointer<vtkBVHMultiBlockVolumeMapper>::New();
  this->PartitionMapper->SetPrototype(mapper);
  this->PartitionMapper->SetRequestedRenderMode(vtkSmartVolumeMapper::GPURenderMode);
  this->PartitionMapper->AddObserver(
    vtkCommand::VolumeMapperRenderEndEvent, this, &vtkBVHVolumeRepresentation::OnMapperRenderEnd);
  this->VolumeMapper = mapper;
}

//------------------------------------------------------------------------------
vtkBVHVolumeRepresentation::~vtkBVHVolumeRepresentation()
{
  this->ImageMapper->RemoveObservers(vtkCommand::VolumeMapperRenderStartEvent);
  this->ImageMapper->RemoveObservers(vtkCommand::VolumeMapperRenderEndEvent);
  this->PartitionMapper->RemoveObservers(vtkCommand::VolumeMapperRenderEndEvent);
}

//------------------------------------------------------------------------------
vtkBVHVolumeMapper* vtkBVHVolumeRepresentation::GetBVHMapper()
{
  return this->ImageMapper;
}

//------------------------------------------------------------------------------
vtkBVHMultiBlockVolumeMapper* vtkBVHVolumeRepresentation::GetPartitionMapper()
{
  return this->PartitionMapper;
}

//------------------------------------------------------------------------------
std::vector<vtkBVHVolumeMapper*> vtkBVHVolumeRepresentation::GetRenderedMappers()
{
  std::vector<vtkBVHVolumeMapper*> mappers;
  if (this->VolumeMapper == this->PartitionMapper)
  {
    for (int i = 0; i < this->PartitionMapper->GetNumberOfRenderedMappers(); ++i)
    {
      mappers.push_back(this->PartitionMapper->GetRenderedMapper(i));
    }
  }
  else
  {
    mappers.push_back(this->ImageMapper);
  }
  return mappers;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::ChooseMapper(vtkDataObject* input)
{
  // Composite inputs (a vtkPartitionedDataSet, or a vtkMultiBlockDataSet of
  // images, which the superclass turns into one) render through the
  // multi-block path.
  vtkVolumeMapper* wanted = nullptr;
  if (vtkCompositeDataSet::SafeDownCast(input))
  {
    wanted = this->PartitionMapper;
  }
  else if (vtkImageData::SafeDownCast(input))
  {
    wanted = this->ImageMapper;
  }
  if (!wanted || wanted == this->VolumeMapper)
  {
    return;
  }
  // The other mapper's textures (the whole volume's) go now, not at exit.
  auto view = vtkPVRenderView::SafeDownCast(this->GetView());
  if (vtkRenderWindow* window = view ? view->GetRenderWindow() : nullptr)
  {
    this->VolumeMapper->ReleaseGraphicsResources(window);
  }
  this->VolumeMapper->RemoveAllInputs();
  this->VolumeMapper = wanted;
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  if (this->VolumeMapper != this->ImageMapper)
  {
    return; // partitions: the superclass set up the multi-block mapper
  }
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
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    this->ChooseMapper(vtkDataObject::GetData(inputVector[0], 0));
  }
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
  if (this->PrintStatistics)
  {
    std::cout << this->StatisticsLine() << std::endl;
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
BVHV_FORWARD(int, RegionSizeByCost)
BVHV_FORWARD(double, CostModelNodeWeight)
BVHV_FORWARD(double, CostModelEditInterval)
BVHV_FORWARD(bool, CostModelInBackground)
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
  // "BVH Volume" is the GPU ray caster: the image mapper is one, and the
  // partitions' smart mappers are held to their GPU mode (constructor).
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::SetGlobalIlluminationReach(float reach)
{
  this->ImageMapper->SetGlobalIlluminationReach(reach);
  this->PartitionMapper->SetGlobalIlluminationReach(reach);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::SetVolumetricScatteringBlending(float blending)
{
  this->ImageMapper->SetVolumetricScatteringBlending(blending);
  this->PartitionMapper->SetVolumetricScatteringBlending(blending);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PrintStatistics: " << this->PrintStatistics << "\n";
  os << indent << "NumberOfRenders: " << this->NumberOfRenders << "\n";
  os << indent << "Mapper in use: " << (this->VolumeMapper == this->PartitionMapper ? "partitions" : "image") << "\n";
  os << indent << "BVHMapper (the image mapper; the partitions' prototype):\n";
  this->ImageMapper->PrintSelf(os, indent.GetNextIndent());
}
