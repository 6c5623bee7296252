// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkSMBVHVolumeRepresentationProxy
 * @brief Client-side proxy of vtkBVHVolumeRepresentation: statistics from the server.
 *
 * A representation proxy lives on the client, the render server and the data
 * server, and ParaView pulls information properties from the first of those
 * in that order: in a client/server session that is the client's object,
 * which holds no data (it only draws the outline) and whose mapper never
 * renders. This proxy pulls its information properties (the mapper
 * statistics) from the data-server root instead, where the volume is
 * rendered. In a builtin session (pvpython, pvbatch) nothing changes.
 *
 * It also keeps the proxy-valued properties it shares with the composite
 * representation's "Volume" subproxy (slice function, transfer functions)
 * pointing at the same proxies: ParaView shares properties from that
 * subproxy to this one only when they change, and the slice plane is set
 * once, when the composite representation is initialized, before any change
 * is propagated. Without it "BVH Volume" would have no slice function, and
 * VTK's ray caster fails to compile its shader for slice blending.
 */
#ifndef vtkSMBVHVolumeRepresentationProxy_h
#define vtkSMBVHVolumeRepresentationProxy_h

#include "vtkBVHVolumePVRepresentationModule.h" // for export macro
#include "vtkSMRepresentationProxy.h"

#include <map>    // for std::map
#include <string> // for std::string

class VTKBVHVOLUMEPVREPRESENTATION_EXPORT vtkSMBVHVolumeRepresentationProxy
  : public vtkSMRepresentationProxy
{
public:
  static vtkSMBVHVolumeRepresentationProxy* New();
  vtkTypeMacro(vtkSMBVHVolumeRepresentationProxy, vtkSMRepresentationProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Follows the parent's (the Volume subproxy's) proxy-valued properties, then pushes.
  void UpdateVTKObjects() override;

protected:
  vtkSMBVHVolumeRepresentationProxy();
  ~vtkSMBVHVolumeRepresentationProxy() override;

  void UpdatePropertyInformationInternal(vtkSMProperty* prop = nullptr) override;

  /// The proxy each proxy-valued property was last pushed with.
  std::map<std::string, vtkSMProxy*> PushedValues;

private:
  vtkSMBVHVolumeRepresentationProxy(const vtkSMBVHVolumeRepresentationProxy&) = delete;
  void operator=(const vtkSMBVHVolumeRepresentationProxy&) = delete;
};

#endif
