// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkBVHVolumeObjectFactory
 * @brief Opt-in override: vtkGPUVolumeRayCastMapper::New() returns a vtkBVHVolumeMapper.
 *
 * Scripts and applications that never name a mapper class get VTK's GPU ray
 * caster from vtkGPUVolumeRayCastMapper::New(), most of them through
 * vtkSmartVolumeMapper, which makes its GPU mappers that way in its
 * constructor. InstallOverride() makes every later such New() return a
 * vtkBVHVolumeMapper (with its defaults: skipping on), so those programs get
 * the skipping without a code change beyond the one call:
 *
 * @code{.py}
 * import bvhvolume
 * bvhvolume.vtkBVHVolumeObjectFactory.InstallOverride()
 * mapper = vtkSmartVolumeMapper()   # its GPU mappers are vtkBVHVolumeMapper
 * n = bvhvolume.vtkBVHVolumeObjectFactory.GetNumberOfMappers()
 * gpu = bvhvolume.vtkBVHVolumeObjectFactory.GetMapper(n - 2)   # its full-resolution one
 * @endcode
 *
 * VTK asks its registered object factories in the order they were registered
 * and takes the first enabled override. The OpenGL module's factory (which
 * returns vtkOpenGLGPUVolumeRayCastMapper) is registered first, so
 * InstallOverride() turns off every other factory's enabled override of
 * vtkGPUVolumeRayCastMapper, then registers this factory; RemoveOverride()
 * unregisters it and turns those overrides back on. Mappers that already
 * exist keep their class (a vtkSmartVolumeMapper made before the call keeps
 * the stock GPU mapper); GetMapper() lists those it made. Calls are
 * idempotent. Not thread-safe, as VTK's factory registry is not: call it
 * before rendering starts. vtkBVHMultiBlockVolumeMapper uses the override
 * for the span of its own Render() only.
 */
#ifndef vtkBVHVolumeObjectFactory_h
#define vtkBVHVolumeObjectFactory_h

#include "vtkBVHVolumeRenderingModule.h" // for export macro
#include "vtkObjectFactory.h"

class vtkBVHVolumeMapper;

class VTKBVHVOLUMERENDERING_EXPORT vtkBVHVolumeObjectFactory : public vtkObjectFactory
{
public:
  static vtkBVHVolumeObjectFactory* New();
  vtkTypeMacro(vtkBVHVolumeObjectFactory, vtkObjectFactory);

  const char* GetVTKSourceVersion() override;
  const char* GetDescription() override;

  /// Registers the override (once) and turns off the other factories'
  /// overrides of vtkGPUVolumeRayCastMapper, so this one is found first.
  static void InstallOverride();
  /// Unregisters it and turns back on what InstallOverride() turned off.
  static void RemoveOverride();
  /// Whether the override is registered now (false again after
  /// RemoveOverride() or vtkObjectFactory::UnRegisterAllFactories()).
  static bool IsOverrideInstalled();

  ///@{
  /// The mappers the override made that still exist, oldest first. A
  /// vtkSmartVolumeMapper keeps its GPU mappers to itself (GetGPUMapper() is
  /// protected; it makes two, the second for its low-resolution mode): this
  /// is how a program reaches them, to read their statistics or change their
  /// settings. Mappers made before a RemoveOverride() stay listed.
  static int GetNumberOfMappers();
  static vtkBVHVolumeMapper* GetMapper(int index);
  ///@}

#ifndef __VTK_WRAP__
  ///@{
  /// C++ only: `Callback(mapper, Data)` runs on every mapper the override
  /// makes, right after it is made (before its first render), until another
  /// is set. SetCreationCallback() returns the one it replaces, so a caller
  /// can put it back (vtkBVHMultiBlockVolumeMapper sets one for the span of
  /// its Render()).
  struct CreationCallback
  {
    void (*Callback)(vtkBVHVolumeMapper* mapper, void* data) = nullptr;
    void* Data = nullptr;
  };
  static CreationCallback SetCreationCallback(const CreationCallback& callback);
  ///@}
#endif

protected:
  vtkBVHVolumeObjectFactory();
  ~vtkBVHVolumeObjectFactory() override = default;

private:
  vtkBVHVolumeObjectFactory(const vtkBVHVolumeObjectFactory&) = delete;
  void operator=(const vtkBVHVolumeObjectFactory&) = delete;
};

#endif
