# Mapper tests: they render, so they need an X display (scripts/test.sh runs
# ctest under xvfb-run -a).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(TestLossless TestLossless.cxx RenderHelpers.h)
target_link_libraries(TestLossless PRIVATE
  BVHVolume::Rendering BVHVolumeTestData GTest::gtest GTest::gtest_main
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
vtk_module_autoinit(TARGETS TestLossless MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
gtest_discover_tests(TestLossless DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS rendering)
# TestLossless again under a probe's or a GL class's environment:
# bvhv_lossless_test(NAME FILTER ENV), FILTER a gtest filter ("" = every
# scene), ENV the environment list.
function(bvhv_lossless_test name filter env)
  if(filter)
    add_test(NAME ${name} COMMAND TestLossless "--gtest_filter=${filter}")
  else()
    add_test(NAME ${name} COMMAND TestLossless)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS rendering TIMEOUT 900 ENVIRONMENT "${env}")
endfunction()
set(_three "*cthead*:*stent*:*lung1*")
# The in-loop re-collect path that hardware GL uses, forced here with two
# intervals per walk, on three volumes.
bvhv_lossless_test(LosslessInLoopRequery "*cthead*:*stent*:*frog*"
  "BVHV_TEST_REQUERY=1;BVHV_TEST_INTERVALS=2")
# Exact positions, held to max diff 0 on every scene: the default jumps
# (whole-binade runs, Module/ExactSteps.h) and, on three volumes, the
# addition-by-addition jumps (BVHV_JUMP_MODE=0, where the extension is missing).
bvhv_lossless_test(LosslessBitExact "" "BVHV_LOSSLESS_BOUND=0")
bvhv_lossless_test(LosslessStepJumps "${_three}" "BVHV_JUMP_MODE=0;BVHV_LOSSLESS_BOUND=0")
# BVHV_JUMP_MODE=4 (one binade run per jump, the rest by additions; the
# hardware-GL default since 2026-12-24, issue 7's notes), held to max diff 0
# here on software GL too.
bvhv_lossless_test(LosslessOneRunJumps "${_three}" "BVHV_JUMP_MODE=4;BVHV_LOSSLESS_BOUND=0")
# The probes BVHV_NEXT_IN_LOOP=1 (the jump to the next interval inside VTK's
# sample loop) with BVHV_JUMP_MODE=5 (that jump spread over the loop's
# passes, one binade run each), held to max diff 0 on three volumes; then
# the same with the in-loop re-collect and two intervals per walk: a walk
# that starts while a jump still owes additions (it failed on all three
# before the owed additions were made first, vtkBVHVolumeNextFS.glsl).
set(_spread "BVHV_NEXT_IN_LOOP=1;BVHV_JUMP_MODE=5;BVHV_LOSSLESS_BOUND=0")
bvhv_lossless_test(LosslessSpreadJumps "${_three}" "${_spread}")
bvhv_lossless_test(LosslessSpreadJumpsRequery "${_three}"
  "${_spread};BVHV_TEST_REQUERY=1;BVHV_TEST_INTERVALS=2")
# The probe BVHV_COVERAGE=1 (the ray start skips its walk where no leaf's
# screen rectangle reaches, Module/ScreenCoverage.h), held to max diff 0 on
# every scene, and the stiff cases under it (below).
bvhv_lossless_test(LosslessScreenCoverage "" "BVHV_COVERAGE=1;BVHV_LOSSLESS_BOUND=0")
# The tree is collapsed for the array-order walk by default since 2026-12-24
# (area ratio 0.6, Module/LinearBvh.h collapseForArrayWalk: the same leaves
# in fewer nodes; LosslessBitExact and LosslessHardwareDefaults hold it);
# the binary tree before it (BVHV_COLLAPSE=1) and the most collapsed one
# (0.05: nearly every leaf under the root) held to max diff 0 too.
bvhv_lossless_test(LosslessBinaryTree "*cthead*:*stent*:*frog*" "BVHV_COLLAPSE=1;BVHV_LOSSLESS_BOUND=0")
bvhv_lossless_test(LosslessFlatTree "*cthead*:*stent*:*frog*"
  "BVHV_COLLAPSE=0.05;BVHV_GL_CLASS=hardware;BVHV_LOSSLESS_BOUND=0")
# Every default a GPU gets (BVHV_GL_CLASS=hardware: one binade run per jump,
# in-loop re-collect, the region size by the cost model), held to max diff 0, on three volumes.
bvhv_lossless_test(LosslessHardwareDefaults "*cthead*:*stent*:*frog*"
  "BVHV_GL_CLASS=hardware;BVHV_LOSSLESS_BOUND=0")

# Stiff and extreme cases, bad input and lifecycle (issue 6): ESS on = ESS off
# = stock on each, clear errors on bad input; the Threading setting's loop.
# One program; the test files are listed in the order their tests run
# (Stiff, BadInput, Lifecycle, Threading).
add_executable(TestStiffCases TestStiffCases.cxx TestBadInput.cxx TestLifecycle.cxx TestThreading.cxx
  StiffCaseHelpers.cxx StiffCaseHelpers.h RenderHelpers.h)
target_link_libraries(TestStiffCases PRIVATE
  BVHVolume::Rendering BVHVolumeTestData GTest::gtest GTest::gtest_main
  VTK::CommonCore VTK::CommonDataModel VTK::CommonTransforms VTK::FiltersSources VTK::ImagingCore
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle
  VTK::glew VTK::opengl)
vtk_module_autoinit(TARGETS TestStiffCases MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
gtest_discover_tests(TestStiffCases DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS rendering)
add_test(NAME StiffScreenCoverage COMMAND TestStiffCases "--gtest_filter=Stiff.*:Lifecycle.MultiBlock*")
set_tests_properties(StiffScreenCoverage PROPERTIES LABELS rendering TIMEOUT 900
  ENVIRONMENT "BVHV_COVERAGE=1;BVHV_GL_CLASS=hardware")

# VTK regression-image tests (vtkRegressionTestImage) against committed
# baselines rendered by the stock mapper: see TestRegressionImages.cxx.
add_executable(TestRegressionImages TestRegressionImages.cxx)
target_link_libraries(TestRegressionImages PRIVATE
  BVHVolume::Rendering BVHVolumeTestData
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources VTK::IOImage VTK::ImagingCore
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle
  VTK::TestingRendering)
vtk_module_autoinit(TARGETS TestRegressionImages MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
set(bvhv_regression_cases
  CompositeShaded MaximumIntensity MinimumIntensity AverageIntensity Additive Isosurface
  Cropping ClippingPlane Jittering CameraInside ParallelProjection IndependentComponents
  OpaqueGeometry BinaryMask DiagnosticNodes DiagnosticSamples)
set(bvhv_baselines "${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline")
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/Temporary")
foreach(c IN LISTS bvhv_regression_cases)
  add_test(NAME Regression.${c}
    COMMAND TestRegressionImages ${c} -V "${bvhv_baselines}/${c}.png"
      -T "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(Regression.${c} PROPERTIES LABELS rendering TIMEOUT 300)
  # The same case with the defaults a GPU gets (see LosslessHardwareDefaults).
  add_test(NAME RegressionHardwareDefaults.${c}
    COMMAND TestRegressionImages ${c} -V "${bvhv_baselines}/${c}.png"
      -T "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(RegressionHardwareDefaults.${c} PROPERTIES LABELS rendering TIMEOUT 300
    ENVIRONMENT "BVHV_GL_CLASS=hardware")
endforeach()
# Regenerates the baselines (stock mapper): cmake --build . --target bvhv_make_baselines
add_custom_target(bvhv_make_baselines
  COMMAND ${CMAKE_COMMAND} -E make_directory "${bvhv_baselines}"
  VERBATIM)
foreach(c IN LISTS bvhv_regression_cases)
  add_custom_command(TARGET bvhv_make_baselines POST_BUILD
    COMMAND TestRegressionImages ${c} --make-baseline "${bvhv_baselines}/${c}.png"
    VERBATIM)
endforeach()
add_dependencies(bvhv_make_baselines TestRegressionImages)
