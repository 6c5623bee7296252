# The plugin: the representation module (../Representation, built into the
# plugin library) and the proxy XML that adds "BVH Volume".
paraview_add_plugin(BVHVolumePlugin
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES BVHVolume::PVRepresentation
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Representation/vtk.module"
  SERVER_MANAGER_XML BVHVolumeRepresentation.xml
  XML_DOCUMENTATION OFF)
