# Prints the paper's table (regions, active, activity time, clusters,
# clustering time) for both clusterings, plus BVH build time and nodes.
add_executable(bvhv_core_table CoreTable.cxx)
target_link_libraries(bvhv_core_table PRIVATE BVHVolume::Core BVHVolumeTestData)
