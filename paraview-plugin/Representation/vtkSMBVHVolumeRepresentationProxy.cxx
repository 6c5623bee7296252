// SPDX-License-Identifier: BSD-3-Clause
#include "vtkSMBVHVolumeRepresentationProxy.h"

#include "vtkObjectFactory.h"
#include "vtkPVSession.h"
#include "vtkSMSession.h"
#include "vtkSMProxyProperty.h"
#include "vtkSMSessionClient.h"
#include <vector>

vtkStandardNewMacro(vtkSMBVHVolumeRepresentationProxy);

//------------------------------------------------------------------------------
vtkSMBVHVolumeRepresentationProxy::vtkSMBVHVolumeRepresentationProxy() = default;

//------------------------------------------------------------------------------
vtkSMBVHVolumeRepresentationProxy::~vtkSMBVHVolumeRepresentationProxy() = default;

//------------------------------------------------------------------------------
void vtkSMBVHVolumeRepresentationProxy::UpdatePropertyInformationInternal(vtkSMProperty* prop)
{
  // Only a client of a remote server has to be told where to pull from.
  const vtkTypeUInt32 location = this->Location;
  const vtkTypeUInt32 servers = location & (vtkPVSession::DATA_SERVER |
                                             vtkPVSession::DATA_SERVER_ROOT |
                                             vtkPVSession::RENDER_SERVER |
                                             vtkPVSession::RENDER_SERVER_ROOT);
  if (vtkSMSessionClient::SafeDownCast(this->GetSession()) && servers != 0)
  {
    this->Location = servers;
    this->Superclass::UpdatePropertyInformationInternal(prop);
    this->Location = location;
  }
  else
  {
    this->Superclass::UpdatePropertyInformationInternal(prop);
  }
}

//------------------------------------------------------------------------------
void vtkSMBVHVolumeRepresentationProxy::UpdateVTKObjects()
{
  // The parent (UniformGridRepresentation) exposes these from its Volume
  // subproxy; point ours at the same proxies.
  vtkSMProxy* parent = this->GetParentProxy();
  for (const char* name :
    { "SliceFunction", "ScalarOpacityFunction", "LookupTable", "TransferFunction2D" })
  {
    auto ours = vtkSMProxyProperty::SafeDownCast(this->GetProperty(name));
    auto theirs = parent ? vtkSMProxyProperty::SafeDownCast(parent->GetProperty(name)) : nullptr;
    if (!ours)
    {
      continue;
    }
    if (theirs && theirs != ours && theirs->GetNumberOfProxies() > 0)
    {
      bool same = theirs->GetNumberOfProxies() == ours->GetNumberOfProxies();
      for (unsigned int i = 0; same && i < theirs->GetNumberOfProxies(); ++i)
      {
        same = theirs->GetProxy(i) == ours->GetProxy(i);
      }
      if (!same)
      {
        // (vtkSMProxyProperty::Copy leaves a null here; set the values.)
        std::vector<vtkSMProxy*> values(theirs->GetNumberOfProxies());
        for (unsigned int i = 0; i < theirs->GetNumberOfProxies(); ++i)
        {
          values[i] = theirs->GetProxy(i);
        }
        ours->SetProxies(static_cast<unsigned int>(values.size()), values.data());
      }
    }
    // A value pushed while its proxy had no server-side object yet reached
    // the representation as null (the slice plane does, at creation). Push
    // it again once that object exists.
    vtkSMProxy* value = ours->GetNumberOfProxies() > 0 ? ours->GetProxy(0) : nullptr;
    if (value && value->GetObjectsCreated() && this->PushedValues[name] != value)
    {
      this->PushedValues[name] = value;
      ours->Modified();
    }
  }
  this->Superclass::UpdateVTKObjects();
}

//------------------------------------------------------------------------------
void vtkSMBVHVolumeRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
