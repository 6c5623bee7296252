# The core's fuzz target (FuzzCore.cxx) and its two drivers:
# - FuzzCoreMain, a plain main() over pseudo-random inputs, built with the
#   project (any compiler, with or without BVHV_SANITIZE) and run by CTest as
#   FuzzCore (BVHV_FUZZ_CASES cases, label "fuzz");
# - FuzzCoreLibFuzzer, clang's libFuzzer with ASan+UBSan. It needs every
#   object of the core compiled for coverage (-fsanitize=fuzzer-no-link), so
#   it is built by configuring this folder on its own with clang, no VTK:
#     CXX=clang++-14 cmake -S Testing/Fuzz -B build/fuzz -G Ninja \
#       -DBVHV_SANITIZE=address,undefined
#   (scripts/sanitize.sh does, and runs it for a fixed time).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(BVHVolumeFuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "The standalone fuzz build is libFuzzer's: configure it with clang++ (have ${CMAKE_CXX_COMPILER_ID})")
  endif()
  find_package(glm REQUIRED)
  include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/BVHVSanitize.cmake")
  # Coverage feedback from the core and the checks alike.
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../../Module" Module)
  set(_bvhv_libfuzzer ON)
else()
  set(_bvhv_libfuzzer OFF)
endif()

add_library(BVHVolumeFuzzCore OBJECT
  FuzzCore.cxx FuzzScene.cxx FuzzTransfer.cxx FuzzGridChecks.cxx FuzzTreeChecks.cxx
  FuzzInput.h FuzzScene.h FuzzInvariants.h)
target_include_directories(BVHVolumeFuzzCore PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Core")
target_link_libraries(BVHVolumeFuzzCore PUBLIC BVHVolume::Core)
target_compile_options(BVHVolumeFuzzCore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# checkJumps' reference is n plain float additions: no fused multiply-adds.
set_source_files_properties(FuzzCore.cxx PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")

if(_bvhv_libfuzzer)
  add_executable(FuzzCoreLibFuzzer)
  target_link_libraries(FuzzCoreLibFuzzer PRIVATE BVHVolumeFuzzCore)
  target_link_options(FuzzCoreLibFuzzer PRIVATE -fsanitize=fuzzer)
else()
  add_executable(FuzzCoreMain FuzzCoreMain.cxx)
  target_link_libraries(FuzzCoreMain PRIVATE BVHVolumeFuzzCore)
  set(BVHV_FUZZ_CASES 20000 CACHE STRING "Cases the FuzzCore CTest test runs")
  add_test(NAME FuzzCore COMMAND FuzzCoreMain ${BVHV_FUZZ_CASES})
  set_tests_properties(FuzzCore PROPERTIES LABELS "core;fuzz" TIMEOUT 600
    PASS_REGULAR_EXPRESSION "FuzzCore: [0-9]+ cases, 0 failures")
endif()
