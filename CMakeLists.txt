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
option(BUILD_SHARED_LIBS "Build the mapper module as a shared library" ON)

find_package(glm REQUIRED)

# -DBVHV_SANITIZE=address,undefined instruments our targets (scripts/sanitize.sh).
include(cmake/BVHVSanitize.cmake)

# The VTK-free core.
add_subdirectory(Module)

# Everything that touches VTK: the mapper module in Rendering/, its Python
# wrapping, the tests, examples and benchmarks. Python first: VTK's wrapping
# needs it (Debian's VTK Python is /usr/bin/python3).
option(BVHV_WRAP_PYTHON "Wrap the mapper for Python (import bvhvolume)" ON)
if(BVHV_WRAP_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
endif()
find_package(VTK REQUIRED COMPONENTS
  CommonCore
  CommonDataModel
  CommonExecutionModel
  FiltersSources
  IOImage
  IOXML
  ImagingCore
  InteractionStyle
  RenderingCore
  RenderingOpenGL2
  RenderingVolume
  RenderingVolumeOpenGL2
  TestingRendering
  glew)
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

# The mapper: a VTK module (Rendering/vtk.module), built standalone here.
include(GNUInstallDirs)
vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module"
  REQUEST_MODULES BVHVolume::Rendering
  PROVIDES_MODULES bvhv_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${bvhv_modules}
  INSTALL_EXPORT BVHVolume
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/bvhvolume"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume"
  VERSION "${PROJECT_VERSION}")

# find_package(BVHVolume): config and version files beside the exported targets.
include(CMakePackageConfigHelpers)
configure_file(cmake/bvhvolume-config.cmake.in
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume/bvhvolume-config.cmake" @ONLY)
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume/bvhvolume-config-version.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume/bvhvolume-config.cmake"
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume/bvhvolume-config-version.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume")

if(BVHV_WRAP_PYTHON)
  if(NOT VTK_WRAP_PYTHON)
    message(FATAL_ERROR "BVHV_WRAP_PYTHON is ON but this VTK was built without Python wrapping")
  endif()
  # build/python/bvhvolume/: the wrapped module plus __init__.py.
  set(BVHV_PYTHON_DESTINATION "python" CACHE STRING "Where the bvhvolume package goes (relative)")
  vtk_module_wrap_python(
    MODULES ${bvhv_modules}
    TARGET BVHVolume::Python
    PYTHON_PACKAGE "bvhvolume"
    MODULE_DESTINATION "${BVHV_PYTHON_DESTINATION}"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume"
    INSTALL_EXPORT BVHVolumePython
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF)
  # __init__.py refuses (ImportError) a Python whose VTK is not this one.
  configure_file(Wrapping/Python/bvhvolume/__init__.py.in
    "${CMAKE_BINARY_DIR}/${BVHV_PYTHON_DESTINATION}/bvhvolume/__init__.py" @ONLY)
  install(FILES "${CMAKE_BINARY_DIR}/${BVHV_PYTHON_DESTINATION}/bvhvolume/__init__.py"
    DESTINATION "${BVHV_PYTHON_DESTINATION}/bvhvolume")
endif()

option(BVHV_BUILD_EXAMPLES "Build the examples (Examples/)" ON)
if(BVHV_BUILD_EXAMPLES)
  add_subdirectory(Examples)
endif()

if(BVHV_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()

# ParaView plugin ("BVH Volume" representation): only against ParaView 5.11's
# VTK 9.2 (scripts/build.sh vtk92 -DBVHV_BUILD_PARAVIEW_PLUGIN=ON).
option(BVHV_BUILD_PARAVIEW_PLUGIN "Build the ParaView plugin (paraview-plugin/; needs paraview-dev, VTK from ParaView)" OFF)
if(BVHV_BUILD_PARAVIEW_PLUGIN)
  add_subdirectory(paraview-plugin)
endif()
