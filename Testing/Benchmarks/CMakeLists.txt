# Prints the paper's table (regions, active, activity time, clusters,
# clustering time) for both clusterings, plus BVH build time and nodes.
add_executable(bvhv_core_table CoreTable.cxx)
target_link_libraries(bvhv_core_table PRIVATE BVHVolume::Core BVHVolumeTestData)

# BVH nodes a ray visits in its first-K walk: the shader's array order
# against a near-child-first order (a CPU prediction for the GPU, issue 7).
add_executable(bvhv_walk_order WalkOrder.cxx)
target_link_libraries(bvhv_walk_order PRIVATE BVHVolume::Core BVHVolumeTestData)

# Samples, BVH nodes and intervals of the shader's skipping loop per region
# size, counted on the CPU (Module/SkipCost.h), and a cost model's pick (issue 7).
add_executable(bvhv_skip_cost SkipCostTool.cxx)
target_link_libraries(bvhv_skip_cost PRIVATE BVHVolume::Core BVHVolumeTestData)

# The same counts per pixel against the shader's exact diagnostic counts
# (one CPU ray per pixel). Its test holds the node totals within 3% in the
# views where the queries that ran to the far plane differed by 6-26%.
add_executable(bvhv_cost_pixels CostPixels.cxx)
target_link_libraries(bvhv_cost_pixels PRIVATE BVHVolume::Rendering BVHVolume::Core
  VTK::IOImage VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS bvhv_cost_pixels MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
foreach(view IN ITEMS "4;0;0;0" "32;0;0;0" "4;30;20;0" "4;30;20;1")
  string(REPLACE ";" "_" view_name "${view}")
  add_test(NAME CostModel.PerPixel_${view_name}
    COMMAND bvhv_cost_pixels "${BVHV_DATA_DIR}/stent.mha" ${view} 0.5 3)
  set_tests_properties(CostModel.PerPixel_${view_name} PROPERTIES LABELS "rendering" TIMEOUT 120)
endforeach()

# bvhv_egl_bench: the mapper benchmark without X, through an EGL context of
# its own (the GPU machine: scripts/gpu/). Only where EGL is found.
find_package(OpenGL COMPONENTS EGL)
if(OpenGL_EGL_FOUND)
  add_executable(bvhv_egl_bench EglBench.cxx EglBenchContext.cxx EglBenchVolumes.cxx
    EglBenchRun.cxx EglBenchTables.cxx EglBenchVariants.cxx EglBenchVariantSpec.cxx EglBenchCsv.cxx EglBenchRectilinear.cxx
    EglBenchInteractive.cxx EglBenchCommon.h)
  target_link_libraries(bvhv_egl_bench PRIVATE
    BVHVolume::Rendering BVHVolumeTestData OpenGL::EGL
    VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::ImagingCore VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::glew)
  # Our glewInit must win over libGLEW's (see EglBenchContext.cxx).
  target_link_options(bvhv_egl_bench PRIVATE LINKER:--export-dynamic-symbol=glewInit)
  target_link_libraries(bvhv_egl_bench PRIVATE ${CMAKE_DL_LIBS})
  vtk_module_autoinit(TARGETS bvhv_egl_bench MODULES
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  # Its variants and --csv on Mesa's surfaceless EGL (no display): images
  # equal stock's, the TF-edit frame in the orbit's own pipeline, the row's
  # statistics the orbit's TF's, the empty rows' window frame.
  if(Python3_EXECUTABLE)
    add_test(NAME Benchmarks.EglBench
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_egl_bench.py"
        "$<TARGET_FILE:bvhv_egl_bench>" "${BVHV_DATA_DIR}")
    set_tests_properties(Benchmarks.EglBench PROPERTIES LABELS "python;rendering;benchmark"
      TIMEOUT 300 ENVIRONMENT "${BVHV_PYTHON_TEST_ENV}")
  endif()
else()
  message(STATUS "BVHVolume: EGL not found, bvhv_egl_bench not built")
endif()

# Smoke test of the benchmark suite (bvhv_bench.py --tiny: one volume, two
# views, a 96^2 window, ~30 s): files written, numbers sane, and the checks
# shown to catch a corrupted CSV. Needs matplotlib and scikit-image
# (scripts/setup.sh installs them) and a display (scripts/test.sh: xvfb-run).
if(BVHV_WRAP_PYTHON)
  add_test(NAME Benchmarks.SuiteSmoke
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/bvhv_bench_smoke.py"
      "${CMAKE_CURRENT_BINARY_DIR}/bench_smoke" --core-table "$<TARGET_FILE:bvhv_core_table>")
  set_tests_properties(Benchmarks.SuiteSmoke PROPERTIES LABELS "python;rendering;benchmark"
    TIMEOUT 300 ENVIRONMENT "${BVHV_PYTHON_TEST_ENV}")
endif()

# floor.py (the floor table of a GPU variants run) on a table worked out by
# hand: pure Python, no VTK, no display.
if(Python3_EXECUTABLE)
  add_test(NAME Benchmarks.Floor
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_floor.py")
  set_tests_properties(Benchmarks.Floor PROPERTIES LABELS "python;benchmark" TIMEOUT 60)
endif()
