# Real volumes are installed into data/ by scripts/setup.sh.
set(BVHV_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH "Folder with the real test volumes")

# Warnings for every test, benchmark and fuzz target below (Module sets its
# own, with -Wpedantic; GoogleTest and VTK are found, not built here).
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall> $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wextra>)

add_subdirectory(Data)
add_subdirectory(Core)
add_subdirectory(Rendering)
add_subdirectory(Python)
add_subdirectory(Benchmarks)
add_subdirectory(GLSL)
add_subdirectory(Package)
add_subdirectory(Fuzz)
add_subdirectory(Examples)
