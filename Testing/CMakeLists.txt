# Real volumes are installed into data/ by scripts/setup.sh.
set(BVHV_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH "Folder with the real test volumes")

# Warnings for every test, benchmark and fuzz target below (Module sets its
# own, with -Wpedantic; GoogleTest and VTK are found, not built here).
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall> $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wextra>)

# The environment of the tests run by the Python the module was built
# against (Python/, Examples/): the bvhvolume package, and a private VTK's
# Python modules and libraries where VTK is not the system's.
set(BVHV_VTK_PYTHONPATH "" CACHE PATH "Extra PYTHONPATH for VTK's Python modules (a private VTK prefix)")
set(BVHV_VTK_LIBRARY_PATH "" CACHE PATH "Extra LD_LIBRARY_PATH for VTK's libraries (a private VTK prefix)")
set(pythonpath "${CMAKE_BINARY_DIR}/${BVHV_PYTHON_DESTINATION}")
if(BVHV_VTK_PYTHONPATH)
  string(APPEND pythonpath ":${BVHV_VTK_PYTHONPATH}")
endif()
set(BVHV_PYTHON_TEST_ENV "PYTHONPATH=${pythonpath}" "BVHV_DATA_DIR=${BVHV_DATA_DIR}")
if(BVHV_VTK_LIBRARY_PATH)
  list(APPEND BVHV_PYTHON_TEST_ENV "LD_LIBRARY_PATH=${BVHV_VTK_LIBRARY_PATH}")
endif()

add_subdirectory(Data)
add_subdirectory(Core)
add_subdirectory(Rendering)
add_subdirectory(Python)
add_subdirectory(Benchmarks)
add_subdirectory(GLSL)
add_subdirectory(Package)
add_subdirectory(Fuzz)
add_subdirectory(Examples)
