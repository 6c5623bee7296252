# Examples of vtkBVHVolumeMapper (added by the root CMakeLists.txt when
# BVHV_BUILD_EXAMPLES is ON). The Python examples next to this file need no
# build step beyond the bvhvolume package; see README.md.
add_subdirectory(cxx)
