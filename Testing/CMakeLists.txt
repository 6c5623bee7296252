# Real volumes are installed into data/ by scripts/setup.sh.
set(BVHV_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH "Folder with the real test volumes")

add_subdirectory(Data)
add_subdirectory(Core)
add_subdirectory(Rendering)
add_subdirectory(Python)
add_subdirectory(Benchmarks)
add_subdirectory(GLSL)
add_subdirectory(Package)
add_subdirectory(Fuzz)
