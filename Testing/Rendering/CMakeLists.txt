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
