find_package(GTest REQUIRED)
include(GoogleTest)

set(tests
  TestParallel
  TestRegionGrid
  TestOpacityTable
  TestActivity
  TestClustering
  TestBvh
  TestCollapsedBvh
  TestFirstLeaves
  TestEmptySpaceSkipper
  TestExactSteps
  TestSkipCost
  TestTightBoxes
  TestScreenCoverage
  TestRealVolumes)
foreach(t IN LISTS tests)
  add_executable(${t} ${t}.cxx TestHelpers.h FloatAdditions.h)
  target_link_libraries(${t} PRIVATE BVHVolume::Core BVHVolumeTestData GTest::gtest GTest::gtest_main)
  # Real volumes take a while on 2 cores; the others run in seconds.
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS core)
endforeach()
target_sources(TestFirstLeaves PRIVATE BvhTestCases.h TestRays.h)
target_sources(TestBvh PRIVATE BvhTestCases.h)
target_sources(TestCollapsedBvh PRIVATE BvhTestCases.h)
# The reference is n plain float additions: no fused multiply-adds.
target_compile_options(TestExactSteps PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
