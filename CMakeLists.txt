# BVHVolume: region-clustered BVH empty-space skipping for VTK volume rendering.
# Builds standalone against an installed VTK (Debian VTK 9.1 or ParaView
# 5.11's bundled VTK 9.2): cmake -S . -B build -DVTK_DIR=...
cmake_minimum_required(VERSION 3.16)
project(BVHVolume VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BVHV_BUILD_TESTING "Build the tests and benchmarks" ON)

find_package(glm REQUIRED)

# The VTK-free core.
add_subdirectory(Module)

# Everything that touches VTK (data readers for tests and benchmarks today,
# the mapper in Rendering/ next).
find_package(VTK REQUIRED COMPONENTS
  CommonCore
  CommonDataModel
  IOImage
  IOXML)
message(STATUS "BVHVolume: building against VTK ${VTK_VERSION} (${VTK_DIR})")

# A VTK unpacked into a private prefix (Debian's 9.1 beside ParaView's 9.2) is
# found by our binaries through RPATH; old-style RPATH (not RUNPATH) also
# covers VTK's own libraries loading each other.
get_target_property(_bvhv_vtk_lib VTK::CommonCore LOCATION)
get_filename_component(_bvhv_vtk_libdir "${_bvhv_vtk_lib}" DIRECTORY)
if(NOT _bvhv_vtk_libdir MATCHES "^/usr/lib")
  list(APPEND CMAKE_BUILD_RPATH "${_bvhv_vtk_libdir}")
  add_link_options(LINKER:--disable-new-dtags)
endif()

if(BVHV_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()
