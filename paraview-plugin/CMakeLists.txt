# ParaView plugin "BVHVolumePlugin": a "BVH Volume" representation type for
# image data, rendered by vtkBVHVolumeMapper (BVHVolume::Rendering, built by
# the root project). Only for the ParaView flavour (VTK 9.2 = ParaView 5.11's
# VTK): configure the root project with -DBVHV_BUILD_PARAVIEW_PLUGIN=ON.
#
# Output: <build>/lib/paraview-5.11/plugins/BVHVolumePlugin/BVHVolumePlugin.so
# (build-tree RPATH finds libvtkBVHVolumeRendering.so in <build>/lib).

if(VTK_VERSION VERSION_LESS "9.2")
  message(FATAL_ERROR "BVHV_BUILD_PARAVIEW_PLUGIN needs the project built against ParaView's "
    "VTK (9.2 for ParaView 5.11: scripts/build.sh vtk92), not VTK ${VTK_VERSION}")
endif()

# ParaView's CMake wants Python found first; COMPONENTS keeps it from
# demanding Qt (Debian's paraview-dev).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(ParaView REQUIRED COMPONENTS RemotingViews)
message(STATUS "BVHVolume: ParaView plugin against ParaView ${ParaView_VERSION} (${ParaView_DIR})")
if(NOT TARGET BVHVolume::Rendering)
  message(FATAL_ERROR "paraview-plugin needs the BVHVolume::Rendering module of the root project")
endif()

include(GNUInstallDirs)
set(BVHV_PARAVIEW_PLUGIN_SUBDIR "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
  CACHE STRING "Plugin folder below the library folder")

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS bvhv_plugins
  REQUIRES_MODULES bvhv_plugin_required_modules
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
foreach(module IN LISTS bvhv_plugin_required_modules)
  if(NOT TARGET "${module}")
    message(FATAL_ERROR "BVHVolumePlugin needs module ${module}")
  endif()
endforeach()

paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${BVHV_PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME "bvhvolume.plugins.xml"
  PLUGINS ${bvhv_plugins}
  AUTOLOAD ${bvhv_plugins})

set(BVHV_PARAVIEW_PLUGIN_DIR
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${BVHV_PARAVIEW_PLUGIN_SUBDIR}/BVHVolumePlugin")

if(BVHV_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
