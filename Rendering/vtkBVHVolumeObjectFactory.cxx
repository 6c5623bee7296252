// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeObjectFactory.h"

#include "vtkBVHVolumeMapper.h"
#include "vtkObjectFactoryCollection.h"
#include "vtkSmartPointer.h"
#include "vtkVersionMacros.h"
#include "vtkWeakPointer.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkBVHVolumeObjectFactory);

namespace
{
constexpr const char* OverriddenClass = "vtkGPUVolumeRayCastMapper";

/// An override of OverriddenClass that InstallOverride() turned off.
struct TurnedOff
{
  vtkWeakPointer<vtkObjectFactory> Factory;
  std::string Subclass;
};

struct OverrideState
{
  vtkSmartPointer<vtkBVHVolumeObjectFactory> Factory; // ours, while installed
  std::vector<TurnedOff> TurnedOffOverrides;
  std::vector<vtkWeakPointer<vtkBVHVolumeMapper>> Made; // live ones, oldest first
  vtkBVHVolumeObjectFactory::CreationCallback OnCreate;
};

OverrideState& state()
{
  static OverrideState s;
  return s;
}

void pruneMade()
{
  auto& made = state().Made;
  made.erase(std::remove_if(made.begin(), made.end(),
               [](const vtkWeakPointer<vtkBVHVolumeMapper>& m) { return !m; }),
    made.end());
}

vtkObject* createMapper()
{
  vtkBVHVolumeMapper* m = vtkBVHVolumeMapper::New();
  pruneMade();
  state().Made.emplace_back(m);
  const auto& onCreate = state().OnCreate;
  if (onCreate.Callback)
  {
    onCreate.Callback(m, onCreate.Data);
  }
  return m;
}

bool isRegistered(vtkObjectFactory* factory)
{
  if (!factory)
  {
    return false;
  }
  vtkObjectFactoryCollection* all = vtkObjectFactory::GetRegisteredFactories();
  vtkCollectionSimpleIterator it;
  all->InitTraversal(it);
  while (vtkObjectFactory* f = all->GetNextObjectFactory(it))
  {
    if (f == factory)
    {
      return true;
    }
  }
  return false;
}
} // namespace

vtkBVHVolumeObjectFactory::vtkBVHVolumeObjectFactory()
{
  this->RegisterOverride(OverriddenClass, "vtkBVHVolumeMapper",
    "GPU ray casting with lossless BVH empty-space skipping (BVHVolume)", 1,
    createMapper);
}

const char* vtkBVHVolumeObjectFactory::GetVTKSourceVersion()
{
  return VTK_SOURCE_VERSION;
}

const char* vtkBVHVolumeObjectFactory::GetDescription()
{
  return "BVHVolume: vtkGPUVolumeRayCastMapper::New() returns a vtkBVHVolumeMapper";
}

void vtkBVHVolumeObjectFactory::InstallOverride()
{
  OverrideState& s = state();
  if (isRegistered(s.Factory))
  {
    return;
  }
  // A factory unregistered behind our back (UnRegisterAllFactories) leaves
  // records of overrides that are gone with their factories; start afresh.
  s.TurnedOffOverrides.clear();
  vtkObjectFactoryCollection* all = vtkObjectFactory::GetRegisteredFactories();
  vtkCollectionSimpleIterator it;
  all->InitTraversal(it);
  while (vtkObjectFactory* f = all->GetNextObjectFactory(it))
  {
    for (int i = 0; i < f->GetNumberOfOverrides(); ++i)
    {
      const char* name = f->GetClassOverrideName(i);
      const char* with = f->GetClassOverrideWithName(i);
      if (name && with && std::strcmp(name, OverriddenClass) == 0 && f->GetEnableFlag(i))
      {
        s.TurnedOffOverrides.push_back({ f, with });
      }
    }
  }
  for (const TurnedOff& t : s.TurnedOffOverrides)
  {
    t.Factory->SetEnableFlag(0, OverriddenClass, t.Subclass.c_str());
  }
  s.Factory = vtkSmartPointer<vtkBVHVolumeObjectFactory>::New();
  vtkObjectFactory::RegisterFactory(s.Factory);
}

void vtkBVHVolumeObjectFactory::RemoveOverride()
{
  OverrideState& s = state();
  if (isRegistered(s.Factory))
  {
    vtkObjectFactory::UnRegisterFactory(s.Factory);
  }
  s.Factory = nullptr;
  for (const TurnedOff& t : s.TurnedOffOverrides)
  {
    if (isRegistered(t.Factory))
    {
      t.Factory->SetEnableFlag(1, OverriddenClass, t.Subclass.c_str());
    }
  }
  s.TurnedOffOverrides.clear();
}

bool vtkBVHVolumeObjectFactory::IsOverrideInstalled()
{
  return isRegistered(state().Factory);
}

int vtkBVHVolumeObjectFactory::GetNumberOfMappers()
{
  pruneMade();
  return static_cast<int>(state().Made.size());
}

vtkBVHVolumeMapper* vtkBVHVolumeObjectFactory::GetMapper(int index)
{
  pruneMade();
  const auto& made = state().Made;
  if (index < 0 || index >= static_cast<int>(made.size()))
  {
    vtkGenericWarningMacro(<< "vtkBVHVolumeObjectFactory::GetMapper(" << index << "): "
                           << made.size() << " mappers made by the override exist");
    return nullptr;
  }
  return made[index];
}

vtkBVHVolumeObjectFactory::CreationCallback vtkBVHVolumeObjectFactory::SetCreationCallback(
  const CreationCallback& callback)
{
  CreationCallback previous = state().OnCreate;
  state().OnCreate = callback;
  return previous;
}
