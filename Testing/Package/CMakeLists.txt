# find_package(BVHVolume) from another project: install this build into a
# scratch prefix, configure and build Testing/Package/consumer against it,
# run it.
set(prefix "${CMAKE_CURRENT_BINARY_DIR}/prefix")
set(consumer_build "${CMAKE_CURRENT_BINARY_DIR}/consumer-build")
add_test(NAME Package.Install
  COMMAND "${CMAKE_COMMAND}" --install "${CMAKE_BINARY_DIR}" --prefix "${prefix}")
add_test(NAME Package.Configure
  COMMAND "${CMAKE_COMMAND}" -S "${CMAKE_CURRENT_SOURCE_DIR}/consumer" -B "${consumer_build}"
    -G "${CMAKE_GENERATOR}" "-DBVHVolume_DIR=${prefix}/${CMAKE_INSTALL_LIBDIR}/cmake/bvhvolume"
    "-DVTK_DIR=${VTK_DIR}" "-Dglm_DIR=${glm_DIR}"
    "-DCMAKE_BUILD_RPATH=${prefix}/${CMAKE_INSTALL_LIBDIR};${_bvhv_vtk_libdir}")
add_test(NAME Package.Build COMMAND "${CMAKE_COMMAND}" --build "${consumer_build}")
add_test(NAME Package.Run COMMAND "${consumer_build}/consumer")
set_tests_properties(Package.Install PROPERTIES FIXTURES_SETUP bvhv_installed LABELS package)
set_tests_properties(Package.Configure PROPERTIES FIXTURES_REQUIRED bvhv_installed
  FIXTURES_SETUP bvhv_consumer_configured LABELS package)
set_tests_properties(Package.Build PROPERTIES FIXTURES_REQUIRED bvhv_consumer_configured
  FIXTURES_SETUP bvhv_consumer_built LABELS package)
set_tests_properties(Package.Run PROPERTIES FIXTURES_REQUIRED bvhv_consumer_built LABELS package)
if(BVHV_VTK_LIBRARY_PATH)
  # A VTK in a private prefix: its libraries load each other through the path.
  set_tests_properties(Package.Run PROPERTIES ENVIRONMENT "LD_LIBRARY_PATH=${BVHV_VTK_LIBRARY_PATH}")
endif()
