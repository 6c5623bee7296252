# BVHV_SANITIZE: sanitizers for the targets of this project only (the core,
# the Rendering module, tests, examples, benchmarks). VTK, Mesa and GoogleTest
# are prebuilt, so they stay uninstrumented; their allocations are still
# intercepted by ASan/LSan (hence Testing/Sanitizers/lsan.supp).
#   -DBVHV_SANITIZE=OFF                (default)
#   -DBVHV_SANITIZE=address,undefined  (what scripts/sanitize.sh builds)
# Any list GCC or Clang accept for -fsanitize= works. UBSan findings abort
# (-fno-sanitize-recover=undefined), so a test cannot pass over one.
# Included by the root CMakeLists.txt and by the standalone Testing/Fuzz
# project; it acts on the directory that includes it and everything below.
set(BVHV_SANITIZE "OFF" CACHE STRING
  "Sanitizers for our targets (not VTK): OFF, or a -fsanitize= list such as address,undefined")
if(BVHV_SANITIZE AND NOT BVHV_SANITIZE STREQUAL "OFF")
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "BVHV_SANITIZE needs GCC or Clang (have ${CMAKE_CXX_COMPILER_ID})")
  endif()
  message(STATUS "BVHVolume: -fsanitize=${BVHV_SANITIZE} on our targets")
  add_compile_options(-fsanitize=${BVHV_SANITIZE} -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${BVHV_SANITIZE})
endif()
