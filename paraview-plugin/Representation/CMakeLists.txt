# The plugin's own VTK module: the representation (mapper swapped for
# vtkBVHVolumeMapper) and its client-side proxy class (statistics pulled from
# the server). All empty-space skipping lives in BVHVolume::Rendering, the
# root project's module; nothing here skips anything.
vtk_module_add_module(BVHVolume::PVRepresentation
  FORCE_STATIC
  CLASSES
    vtkBVHVolumeRepresentation
    vtkSMBVHVolumeRepresentationProxy
  SOURCES
    vtkBVHVolumeRepresentationStatistics.cxx)
