// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHMultiBlockVolumeMapper.h"

#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeObjectFactory.h"
#include "vtkCommand.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkRectilinearGrid.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <optional>

vtkStandardNewMacro(vtkBVHMultiBlockVolumeMapper);

namespace
{
/// Leaves of a composite input that are neither images nor rectilinear
/// grids (empty leaves are skipped, as the superclass skips them).
int CountUnsupportedBlocks(vtkDataObject* input)
{
  auto composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite)
  {
    return 0;
  }
  int count = 0;
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(composite->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* block = it->GetCurrentDataObject();
    if (block && !vtkImageData::SafeDownCast(block) && !vtkRectilinearGrid::SafeDownCast(block))
    {
      ++count;
    }
  }
  return count;
}

/// For the span of one Render(): the override installed (unless it already
/// was) and the creation callback set; both put back as they were.
class OverrideScope
{
public:
  OverrideScope(const vtkBVHVolumeObjectFactory::CreationCallback& callback)
    : InstalledHere(!vtkBVHVolumeObjectFactory::IsOverrideInstalled())
  {
    if (this->InstalledHere)
    {
      vtkBVHVolumeObjectFactory::InstallOverride();
    }
    this->Previous = vtkBVHVolumeObjectFactory::SetCreationCallback(callback);
  }
  ~OverrideScope()
  {
    vtkBVHVolumeObjectFactory::SetCreationCallback(this->Previous);
    if (this->InstalledHere)
    {
      vtkBVHVolumeObjectFactory::RemoveOverride();
    }
  }
  OverrideScope(const OverrideScope&) = delete;
  OverrideScope& operator=(const OverrideScope&) = delete;

private:
  bool InstalledHere;
  vtkBVHVolumeObjectFactory::CreationCallback Previous;
};
}

//------------------------------------------------------------------------------
vtkBVHMultiBlockVolumeMapper::vtkBVHMultiBlockVolumeMapper()
  : Prototype(vtkSmartPointer<vtkBVHVolumeMapper>::New())
{
}

//------------------------------------------------------------------------------
vtkBVHMultiBlockVolumeMapper::~vtkBVHMultiBlockVolumeMapper()
{
  // A block mapper can outlive this mapper (a script holding it): take the
  // observer off it. (VTK's member-function observers hold a weak pointer to
  // this object, so a left-over one would do nothing; this keeps the block
  // mapper's observer list clean.)
  for (const Block& block : this->Blocks)
  {
    if (block.Mapper)
    {
      block.Mapper->RemoveObserver(block.Observer);
    }
  }
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::SetPrototype(vtkBVHVolumeMapper* prototype)
{
  if (!prototype)
  {
    vtkErrorMacro("SetPrototype: a vtkBVHVolumeMapper is needed (got null); keeping the current one");
    return;
  }
  if (this->Prototype != prototype)
  {
    this->Prototype = prototype;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
vtkBVHVolumeMapper* vtkBVHMultiBlockVolumeMapper::GetPrototype()
{
  return this->Prototype;
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::CopySkippingSettings(
  vtkBVHVolumeMapper* from, vtkBVHVolumeMapper* to)
{
  if (!from || !to || from == to)
  {
    return;
  }
  // The setters leave the MTime alone when the value does not change.
  to->SetEmptySpaceSkipping(from->GetEmptySpaceSkipping());
  to->SetRegionSize(from->GetRegionSize());
  to->SetRegionSizeByCost(from->GetRegionSizeByCost());
  to->SetCostModelNodeWeight(from->GetCostModelNodeWeight());
  to->SetCostModelEditInterval(from->GetCostModelEditInterval());
  to->SetCostModelInBackground(from->GetCostModelInBackground());
  to->SetClusteringMethod(from->GetClusteringMethod());
  to->SetMaxEmptyFraction(from->GetMaxEmptyFraction());
  to->SetTightBoxes(from->GetTightBoxes());
  to->SetMaxActiveFraction(from->GetMaxActiveFraction());
  to->SetThreading(from->GetThreading());
  to->SetDiagnosticMode(from->GetDiagnosticMode());
  to->SetDiagnosticScale(from->GetDiagnosticScale());
  to->SetDiagnosticCounts(from->GetDiagnosticCounts());
  to->SetInLoopRequery(from->GetInLoopRequery());
  to->SetExactSamplePositions(from->GetExactSamplePositions());
  to->SetIntervalsPerQuery(from->GetIntervalsPerQuery());
  to->SetIntervalMergeGap(from->GetIntervalMergeGap());
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::OnMapperCreated(vtkBVHVolumeMapper* mapper, void* data)
{
  auto self = static_cast<vtkBVHMultiBlockVolumeMapper*>(data);
  CopySkippingSettings(self->Prototype, mapper);
  Block block;
  block.Mapper = mapper;
  block.Observer = mapper->AddObserver(
    vtkCommand::VolumeMapperRenderEndEvent, self, &vtkBVHMultiBlockVolumeMapper::OnBlockRendered);
  self->PruneBlockMappers();
  self->Blocks.push_back(block);
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::OnBlockRendered(vtkObject* caller, unsigned long, void*)
{
  if (this->InRender)
  {
    this->Rendered.emplace_back(static_cast<vtkBVHVolumeMapper*>(caller));
  }
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::PruneBlockMappers()
{
  this->Blocks.erase(std::remove_if(this->Blocks.begin(), this->Blocks.end(),
                       [](const Block& b) { return !b.Mapper; }),
    this->Blocks.end());
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->Rendered.clear();
  // The superclass dereferences the input unchecked, and a null image for
  // the second block that is not an image (VTK 9.1 and 9.2: a crash).
  vtkDataObject* input =
    this->GetNumberOfInputConnections(0) < 1 ? nullptr : this->GetInputDataObject(0, 0);
  if (!input)
  {
    vtkErrorMacro("Render: no input (a vtkMultiBlockDataSet or vtkPartitionedDataSet of images)");
    return;
  }
  // The superclass makes its smart mappers (and so their GPU mappers) only
  // when the input's MTime moved since it last loaded it.
  const bool reload = input->GetMTime() != this->CheckedInputTime;
  if (reload)
  {
    this->CheckedInputTime = input->GetMTime();
    this->UnsupportedBlocks = CountUnsupportedBlocks(input);
    if (this->UnsupportedBlocks > 1)
    {
      vtkErrorMacro("Render: " << this->UnsupportedBlocks
                               << " blocks of the input are neither vtkImageData nor "
                                  "vtkRectilinearGrid; vtkMultiBlockVolumeMapper cannot skip "
                                  "more than one such block: nothing is drawn");
    }
  }
  if (this->UnsupportedBlocks > 1)
  {
    return;
  }
  this->PruneBlockMappers();
  for (const Block& block : this->Blocks)
  {
    CopySkippingSettings(this->Prototype, block.Mapper);
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  this->InRender = true;
  {
    std::optional<OverrideScope> scope;
    if (reload)
    {
      scope.emplace(vtkBVHVolumeObjectFactory::CreationCallback{
        &vtkBVHMultiBlockVolumeMapper::OnMapperCreated, this });
    }
    this->Superclass::Render(ren, vol);
  }
  this->InRender = false;
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
}

//------------------------------------------------------------------------------
int vtkBVHMultiBlockVolumeMapper::GetNumberOfBlockMappers()
{
  this->PruneBlockMappers();
  return static_cast<int>(this->Blocks.size());
}

//------------------------------------------------------------------------------
vtkBVHVolumeMapper* vtkBVHMultiBlockVolumeMapper::GetBlockMapper(int index)
{
  this->PruneBlockMappers();
  if (index < 0 || index >= static_cast<int>(this->Blocks.size()))
  {
    vtkErrorMacro("GetBlockMapper(" << index << "): " << this->Blocks.size()
                                    << " block mappers exist");
    return nullptr;
  }
  return this->Blocks[index].Mapper;
}

//------------------------------------------------------------------------------
int vtkBVHMultiBlockVolumeMapper::GetNumberOfRenderedMappers()
{
  return static_cast<int>(this->Rendered.size());
}

//------------------------------------------------------------------------------
vtkBVHVolumeMapper* vtkBVHMultiBlockVolumeMapper::GetRenderedMapper(int index)
{
  if (index < 0 || index >= static_cast<int>(this->Rendered.size()))
  {
    vtkErrorMacro("GetRenderedMapper(" << index << "): " << this->Rendered.size()
                                       << " block mappers rendered last frame");
    return nullptr;
  }
  return this->Rendered[index];
}

//------------------------------------------------------------------------------
void vtkBVHMultiBlockVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BlockMappers: " << this->GetNumberOfBlockMappers() << "\n";
  os << indent << "RenderedMappers: " << this->Rendered.size() << "\n";
  os << indent << "Prototype: " << this->Prototype.Get() << "\n";
}
