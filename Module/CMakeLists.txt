# The VTK-free core: regions, activity, clustering, BVH, GPU layout, CPU
# reference traversal. It links GLM only, so a stray VTK include fails to build.
set(classes
  Activity
  ActivityMask
  Bvh
  Clustering
  EmptySpaceSkipper
  ExactSteps
  LinearBvh
  OpacityTable
  Parallel
  RayTraversal
  RegionGrid
  ScreenCoverage
  SkipCost
  SummedAreaTable
  VolumeView)
set(sources SatCubeClustering.cxx GreedyBoxClustering.cxx)
set(headers ScalarConvert.h)
foreach(c IN LISTS classes)
  list(APPEND sources ${c}.cxx)
  list(APPEND headers ${c}.h)
endforeach()

add_library(BVHVolumeCore STATIC ${sources} ${headers})
add_library(BVHVolume::Core ALIAS BVHVolumeCore)
set_target_properties(BVHVolumeCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(BVHVolumeCore PUBLIC cxx_std_17)
target_include_directories(BVHVolumeCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/bvhvolume>)
find_package(Threads REQUIRED)
target_link_libraries(BVHVolumeCore PUBLIC glm::glm PRIVATE Threads::Threads)
target_compile_options(BVHVolumeCore PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# Installed with the mapper module (a shared library links it privately).
include(GNUInstallDirs)
install(TARGETS BVHVolumeCore EXPORT BVHVolume
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
