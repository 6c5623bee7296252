# Python tests of the wrapped mapper (import bvhvolume), run with the Python
# and the VTK the module was built against.
if(NOT BVHV_WRAP_PYTHON)
  return()
endif()
set(env ${BVHV_PYTHON_TEST_ENV}) # Testing/CMakeLists.txt
add_test(NAME Python.API COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeAPI.py")
set_tests_properties(Python.API PROPERTIES LABELS "python;rendering" TIMEOUT 600 ENVIRONMENT "${env}")
# The same with the defaults a GPU gets (BVHV_GL_CLASS=hardware: see Python.Rectilinear.HardwareDefaults).
add_test(NAME Python.API.HardwareDefaults COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeAPI.py")
set_tests_properties(Python.API.HardwareDefaults PROPERTIES LABELS "python;rendering" TIMEOUT 600
  ENVIRONMENT "${env};BVHV_GL_CLASS=hardware")
# Split from Python.API, each also with a GPU's defaults (the cost model on
# there): the region-size cost model; the interactive path (auto-adjusted
# sample distances, the cost model's step and its skip-or-not rule).
foreach(_suite CostModel Interactive)
  foreach(_hw "" ".HardwareDefaults")
    add_test(NAME Python.${_suite}${_hw}
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolume${_suite}.py")
    set(_suiteenv "${env}")
    if(_hw)
      set(_suiteenv "${env};BVHV_GL_CLASS=hardware")
    endif()
    set_tests_properties(Python.${_suite}${_hw} PROPERTIES LABELS "python;rendering" TIMEOUT 600
      ENVIRONMENT "${_suiteenv}")
  endforeach()
endforeach()
# Threading: the CPU passes under vtkSMPTools' Sequential and STDThread backends.
add_test(NAME Python.Threading COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeThreading.py")
set_tests_properties(Python.Threading PROPERTIES LABELS "python;rendering" TIMEOUT 600 ENVIRONMENT "${env}")
# Arrays: point and cell data, arrays picked by name and index, switched between renders.
add_test(NAME Python.Arrays COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeArrays.py")
set_tests_properties(Python.Arrays PROPERTIES LABELS "python;rendering" TIMEOUT 600 ENVIRONMENT "${env}")
# Scenes: two volumes in one renderer (own / shared mapper, shared property, beside a stock mapper).
add_test(NAME Python.Scenes COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeScenes.py")
set_tests_properties(Python.Scenes PROPERTIES LABELS "python;rendering" TIMEOUT 600 ENVIRONMENT "${env}")
# vtkRectilinearGrid inputs: skipping in the grid's coordinates against every sample taken.
add_test(NAME Python.Rectilinear COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeRectilinear.py")
set_tests_properties(Python.Rectilinear PROPERTIES LABELS "python;rendering" TIMEOUT 900 ENVIRONMENT "${env}")
# The same with the defaults a GPU gets (BVHV_GL_CLASS=hardware: one binade
# run per jump, in-loop re-collect; the cost model takes no vtkRectilinearGrid), whose shader llvmpipe would not build
# otherwise: on 2026-12-21 that shader failed to compile on an H100 only.
add_test(NAME Python.Rectilinear.HardwareDefaults
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeRectilinear.py")
set_tests_properties(Python.Rectilinear.HardwareDefaults PROPERTIES LABELS "python;rendering"
  TIMEOUT 900 ENVIRONMENT "${env};BVHV_GL_CLASS=hardware")
# The opt-in object-factory override: vtkSmartVolumeMapper's GPU mapper becomes ours.
add_test(NAME Python.Factory COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHVolumeFactory.py")
set_tests_properties(Python.Factory PROPERTIES LABELS "python;rendering" TIMEOUT 600 ENVIRONMENT "${env}")
# vtkBVHMultiBlockVolumeMapper: a multi-block dataset of images, each block skipped.
add_test(NAME Python.MultiBlock COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBVHMultiBlock.py")
set_tests_properties(Python.MultiBlock PROPERTIES LABELS "python;rendering" TIMEOUT 600 ENVIRONMENT "${env}")
# WholeVolumeExtent: two pieces rendered apart and composited = the whole volume.
add_test(NAME Python.WholeVolumeLattice
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestWholeVolumeLattice.py")
set_tests_properties(Python.WholeVolumeLattice PROPERTIES LABELS "python;rendering" TIMEOUT 600
  ENVIRONMENT "${env}")
# A Python whose VTK is another version gets an ImportError, not a crash: the
# build against a private VTK (9.1) is imported with the system's (9.2) VTK.
if(BVHV_VTK_PYTHONPATH)
  add_test(NAME Python.VersionMismatch
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestVersionMismatch.py")
  set(mismatch_env "BVHV_PACKAGE_DIR=${CMAKE_BINARY_DIR}/${BVHV_PYTHON_DESTINATION}"
    "BVHV_MATCHING_PYTHONPATH=${BVHV_VTK_PYTHONPATH}")
  if(BVHV_VTK_LIBRARY_PATH)
    list(APPEND mismatch_env "LD_LIBRARY_PATH=${BVHV_VTK_LIBRARY_PATH}")
  endif()
  set_tests_properties(Python.VersionMismatch PROPERTIES LABELS "python" TIMEOUT 600
    ENVIRONMENT "${mismatch_env}")
endif()
