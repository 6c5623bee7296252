# bvhv_example: renders a real volume offscreen with vtkBVHVolumeMapper,
# prints the mapper's statistics and frame times, optionally writes a PNG.
add_executable(bvhv_example BVHVolumeExample.cxx)
target_link_libraries(bvhv_example PRIVATE
  BVHVolume::Rendering
  VTK::CommonCore
  VTK::CommonDataModel
  VTK::IOImage
  VTK::IOXML
  VTK::InteractionStyle
  VTK::RenderingCore
  VTK::RenderingOpenGL2
  VTK::RenderingVolume
  VTK::RenderingVolumeOpenGL2)
# The object factories (OpenGL render window, GPU volume mapper, ...).
vtk_module_autoinit(
  TARGETS bvhv_example
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)

# Default volume: ch2better.nii.gz in the data folder (scripts/setup.sh
# installs it there; BVHV_DATA_DIR is the project's cache variable).
if(DEFINED BVHV_DATA_DIR)
  set(_bvhv_example_data "${BVHV_DATA_DIR}")
else()
  set(_bvhv_example_data "${PROJECT_SOURCE_DIR}/data")
endif()
target_compile_definitions(bvhv_example PRIVATE BVHV_DATA_DIR="${_bvhv_example_data}")
target_compile_options(bvhv_example PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
set_target_properties(bvhv_example PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
