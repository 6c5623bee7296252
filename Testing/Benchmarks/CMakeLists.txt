# Prints the paper's table (regions, active, activity time, clusters,
# clustering time) for both clusterings, plus BVH build time and nodes.
add_executable(bvhv_core_table CoreTable.cxx)
target_link_libraries(bvhv_core_table PRIVATE BVHVolume::Core BVHVolumeTestData)

# bvhv_egl_bench: the mapper benchmark without X, through an EGL context of
# its own (the GPU machine: scripts/gpu/). Only where EGL is found.
find_package(OpenGL COMPONENTS EGL)
if(OpenGL_EGL_FOUND)
  add_executable(bvhv_egl_bench EglBench.cxx)
  target_link_libraries(bvhv_egl_bench PRIVATE
    BVHVolume::Rendering BVHVolumeTestData OpenGL::EGL
    VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::glew)
  # Our glewInit must win over libGLEW's (see EglBench.cxx).
  target_link_options(bvhv_egl_bench PRIVATE LINKER:--export-dynamic-symbol=glewInit)
  target_link_libraries(bvhv_egl_bench PRIVATE ${CMAKE_DL_LIBS})
  vtk_module_autoinit(TARGETS bvhv_egl_bench MODULES
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
else()
  message(STATUS "BVHVolume: EGL not found, bvhv_egl_bench not built")
endif()
