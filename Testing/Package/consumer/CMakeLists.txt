# A project outside the tree that uses an installed BVHVolume.
cmake_minimum_required(VERSION 3.16)
project(BVHVolumeConsumer CXX)
find_package(BVHVolume REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore RenderingOpenGL2 RenderingVolumeOpenGL2)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer PRIVATE BVHVolume::Rendering VTK::CommonCore VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS consumer MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
