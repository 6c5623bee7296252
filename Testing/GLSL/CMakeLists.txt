# The GLSL BVH query (Rendering/glsl/vtkBVHVolumeQueryFS.glsl) run headless in
# an OSMesa (llvmpipe) core context, no VTK, against the core's CPU reference
# traversal. Works from the project (Testing/CMakeLists.txt: add_subdirectory(GLSL))
# and from a scratch project that adds Module/ and this folder by path.
find_package(GTest REQUIRED)
include(GoogleTest)

# OSMesa is required, not optional: scripts/setup.sh installs libosmesa6-dev
# (and libgl-dev for GL/glext.h), so a missing one is a broken setup.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(BVHV_OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(TARGET PkgConfig::BVHV_OSMESA)
  set(_bvhv_osmesa PkgConfig::BVHV_OSMESA)
  set(_bvhv_osmesa_where "pkg-config osmesa ${BVHV_OSMESA_VERSION}")
else()
  find_path(BVHV_OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_library(BVHV_OSMESA_LIBRARY NAMES OSMesa OSMesa16 OSMesa32)
  if(NOT BVHV_OSMESA_INCLUDE_DIR OR NOT BVHV_OSMESA_LIBRARY)
    message(FATAL_ERROR
      "BVHVolume GLSL tests: OSMesa not found (neither pkg-config 'osmesa' nor "
      "GL/osmesa.h + libOSMesa). Install libosmesa6-dev (scripts/setup.sh does), "
      "or set BVHV_OSMESA_INCLUDE_DIR and BVHV_OSMESA_LIBRARY.")
  endif()
  set(_bvhv_osmesa "${BVHV_OSMESA_LIBRARY}")
  set(_bvhv_osmesa_where "${BVHV_OSMESA_LIBRARY}")
endif()
find_path(BVHV_GLEXT_INCLUDE_DIR GL/glext.h)
if(NOT BVHV_GLEXT_INCLUDE_DIR)
  message(FATAL_ERROR
    "BVHVolume GLSL tests: GL/glext.h not found. Install libgl-dev (scripts/setup.sh does).")
endif()
message(STATUS "BVHVolume GLSL tests: OSMesa from ${_bvhv_osmesa_where}")

set(_bvhv_glsl_dir "${CMAKE_CURRENT_LIST_DIR}/../../Rendering/glsl")
get_filename_component(_bvhv_glsl_dir "${_bvhv_glsl_dir}" ABSOLUTE)
if(NOT EXISTS "${_bvhv_glsl_dir}/vtkBVHVolumeQueryFS.glsl")
  message(FATAL_ERROR "BVHVolume GLSL tests: ${_bvhv_glsl_dir}/vtkBVHVolumeQueryFS.glsl is missing")
endif()

# One program, one fixture (GlslBvhQueryFixture.h), the tests by topic; the
# sources in this order keep the tests in their order.
add_executable(TestGlslBvhQuery
  TestGlslNextInterval.cxx TestGlslFirstLeaves.cxx TestGlslEmptyBvh.cxx TestGlslExactSteps.cxx
  GlslBvhQueryFixture.cxx GlslBvhQueryFixture.h GlslRunner.cxx GlslRunner.h)
target_include_directories(TestGlslBvhQuery PRIVATE
  "${CMAKE_CURRENT_LIST_DIR}/../Core" "${BVHV_GLEXT_INCLUDE_DIR}")
if(BVHV_OSMESA_INCLUDE_DIR)
  target_include_directories(TestGlslBvhQuery PRIVATE "${BVHV_OSMESA_INCLUDE_DIR}")
endif()
# The shader is read at run time from the source tree, so the test always
# runs the real file (BVHV_GLSL_QUERY_FS in the environment overrides it).
target_compile_definitions(TestGlslBvhQuery PRIVATE BVHV_GLSL_DIR="${_bvhv_glsl_dir}")
target_link_libraries(TestGlslBvhQuery PRIVATE
  BVHVolume::Core ${_bvhv_osmesa} GTest::gtest GTest::gtest_main)
target_compile_options(TestGlslBvhQuery PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# Its CPU reference is n plain float additions: no fused multiply-adds.
set_source_files_properties(TestGlslExactSteps.cxx PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
gtest_discover_tests(TestGlslBvhQuery DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS glsl)
