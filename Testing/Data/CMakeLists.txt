# Loads the real volumes of shared/DATA.md through VTK's readers and hands
# them to the core as owning buffers.
add_library(BVHVolumeTestData STATIC TestVolumes.cxx TestVolumes.h)
target_include_directories(BVHVolumeTestData PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(BVHVolumeTestData
  PUBLIC BVHVolume::Core VTK::CommonCore
  PRIVATE VTK::CommonDataModel VTK::IOImage VTK::IOXML)
target_compile_definitions(BVHVolumeTestData PUBLIC BVHV_DATA_DIR="${BVHV_DATA_DIR}")
