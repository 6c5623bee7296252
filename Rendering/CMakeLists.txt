# BVHVolume::Rendering: vtkBVHVolumeMapper, a VTK module (wrapped for Python
# as bvhvolume.vtkBVHVolumeMapper by the root CMakeLists.txt).
set(classes
  vtkBVHMultiBlockVolumeMapper
  vtkBVHVolumeMapper
  vtkBVHVolumeObjectFactory)

set(private_classes
  vtkBVHVolumeShaderPass)

set(private_sources
  vtkBVHVolumeActivity.cxx
  vtkBVHVolumeCostModel.cxx
  vtkBVHVolumeCoverage.cxx
  vtkBVHVolumeLattice.cxx
  vtkBVHVolumeMapperInput.cxx
  vtkBVHVolumeMapperPrint.cxx
  vtkBVHVolumeMapperRender.cxx
  vtkBVHVolumeNodeTextures.cxx
  vtkBVHVolumeRectilinear.cxx
  vtkBVHVolumeThreads.cxx)
set(private_headers
  vtkBVHVolumeActivity.h
  vtkBVHVolumeCostModel.h
  vtkBVHVolumeCoverage.h
  vtkBVHVolumeLattice.h
  vtkBVHVolumeMapperInternals.h
  vtkBVHVolumeNodeTextures.h
  vtkBVHVolumeRectilinear.h
  vtkBVHVolumeThreads.h)

# GLSL snippets become C strings (vtkBVHVolumeQueryFS etc.).
set(shader_files
  glsl/vtkBVHVolumeQueryFS.glsl
  glsl/vtkBVHVolumeDecFS.glsl
  glsl/vtkBVHVolumeInitFS.glsl
  glsl/vtkBVHVolumeStepFS.glsl
  glsl/vtkBVHVolumeNextFS.glsl
  glsl/vtkBVHVolumeOwedFS.glsl
  glsl/vtkBVHVolumeExitFS.glsl
  glsl/vtkBVHVolumeLatticeFS.glsl
  glsl/vtkBVHVolumeRectilinearFS.glsl)
foreach(shader_file IN LISTS shader_files)
  vtk_encode_string(
    INPUT "${shader_file}"
    HEADER_OUTPUT header
    SOURCE_OUTPUT source)
  list(APPEND private_sources "${source}")
  list(APPEND private_headers "${header}")
endforeach()

vtk_module_add_module(BVHVolume::Rendering
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes}
  SOURCES ${private_sources}
  PRIVATE_HEADERS ${private_headers})
vtk_module_link(BVHVolume::Rendering PRIVATE BVHVolume::Core)
vtk_module_compile_options(BVHVolume::Rendering PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
