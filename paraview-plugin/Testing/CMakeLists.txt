# Headless ParaView tests of the plugin (CTest label "paraview"). Every test
# runs under its own Xvfb (xvfb_run.sh): Debian's ParaView 5.11 is X-only.
#   ctest -L paraview --output-on-failure
find_program(BVHV_PVPYTHON pvpython)
find_program(BVHV_PVBATCH pvbatch)
find_program(BVHV_PVSERVER pvserver)
find_program(BVHV_PARAVIEW paraview)
find_program(BVHV_MPIRUN NAMES mpirun mpiexec)
find_program(BVHV_XVFB Xvfb)
if(NOT BVHV_PVPYTHON OR NOT BVHV_PVBATCH OR NOT BVHV_XVFB)
  message(WARNING "BVHVolume ParaView tests need pvpython, pvbatch and Xvfb; not adding them")
  return()
endif()

set(_xvfb "${CMAKE_CURRENT_SOURCE_DIR}/xvfb_run.sh")
set(_py "${CMAKE_CURRENT_SOURCE_DIR}/Python")
set(_plugin "${BVHV_PARAVIEW_PLUGIN_DIR}/BVHVolumePlugin.so")
set(_out "${CMAKE_CURRENT_BINARY_DIR}/out")
set(_common --data "${BVHV_DATA_DIR}")
set(_env "PYTHONPATH=${_py}" "PYTHONDONTWRITEBYTECODE=1")

function(bvhv_pv_test name timeout)
  add_test(NAME ${name} COMMAND ${_xvfb} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    LABELS "paraview"
    TIMEOUT ${timeout}
    ENVIRONMENT "${_env}"
    # Renders are slow on llvmpipe; the MPI cases use both cores.
    RUN_SERIAL ON)
endfunction()

# Loading: LoadPlugin in pvpython and pvbatch, and PV_PLUGIN_PATH.
foreach(exe pvpython pvbatch)
  string(TOUPPER ${exe} _exe)
  bvhv_pv_test(bvhv_pv_load_${exe} 180
    ${BVHV_${_exe}} ${_py}/TestLoadPlugin.py --plugin ${_plugin} --out ${_out}/load_${exe})
  bvhv_pv_test(bvhv_pv_load_${exe}_plugin_path 180
    ${BVHV_${_exe}} ${_py}/TestLoadPlugin.py --expect-autoload --out ${_out}/load_${exe}_env)
  set_property(TEST bvhv_pv_load_${exe}_plugin_path APPEND PROPERTY
    ENVIRONMENT "PV_PLUGIN_PATH=${BVHV_PARAVIEW_PLUGIN_DIR}")
endforeach()

# 'BVH Volume' = 'Volume' on a real CT volume (composite, shaded, isosurface).
bvhv_pv_test(bvhv_pv_compare_volume 300
  ${BVHV_PVPYTHON} ${_py}/TestCompareVolume.py --plugin ${_plugin} ${_common}
  --out ${_out}/compare)

# The same with the defaults a GPU gets (BVHV_GL_CLASS=hardware: one binade
# run per jump, in-loop re-collect, the cost model; Testing/Rendering's LosslessHardwareDefaults).
bvhv_pv_test(bvhv_pv_compare_volume_hardware_defaults 300
  ${BVHV_PVPYTHON} ${_py}/TestCompareVolume.py --plugin ${_plugin} ${_common}
  --out ${_out}/compare_hw)
set_property(TEST bvhv_pv_compare_volume_hardware_defaults APPEND PROPERTY
  ENVIRONMENT "BVHV_GL_CLASS=hardware")

# Vector arrays: Magnitude and each component, point and cell data.
bvhv_pv_test(bvhv_pv_vector_modes 300
  ${BVHV_PVPYTHON} ${_py}/TestVectorModes.py --plugin ${_plugin} ${_common}
  --out ${_out}/vector)

# The next four, each also with the defaults a GPU gets (suffix
# _hardware_defaults, BVHV_GL_CLASS=hardware: one binade run per jump, in-loop
# re-collect, the region size by the cost model).
foreach(_hw "" _hardware_defaults)
  # Transfer-function and setting edits from Python.
  bvhv_pv_test(bvhv_pv_tf_edit${_hw} 300
    ${BVHV_PVPYTHON} ${_py}/TestTransferFunctionEdit.py --plugin ${_plugin} ${_common}
    --out ${_out}/tf_edit${_hw})
  set(_tests bvhv_pv_tf_edit${_hw})

  if(BVHV_WRAP_PYTHON)
    set(_pkg --bvhvolume-python "${CMAKE_BINARY_DIR}/${BVHV_PYTHON_DESTINATION}")
    # Statistics properties = a standalone vtkBVHVolumeMapper's figures.
    bvhv_pv_test(bvhv_pv_statistics${_hw} 300
      ${BVHV_PVPYTHON} ${_py}/TestStatistics.py --plugin ${_plugin} ${_common}
      --out ${_out}/statistics${_hw} ${_pkg})
    # BVHV_OVERRIDE_GPU_MAPPER=1: ParaView's own "Volume" renders with our mapper
    # (vtkBVHVolumeObjectFactory), image data and partitioned datasets.
    bvhv_pv_test(bvhv_pv_override${_hw} 300
      ${BVHV_PVBATCH} ${_py}/TestOverride.py --plugin ${_plugin} ${_common}
      --out ${_out}/override${_hw} ${_pkg})
    set_property(TEST bvhv_pv_override${_hw} APPEND PROPERTY ENVIRONMENT
      "BVHV_OVERRIDE_GPU_MAPPER=1")
    # "BVH Volume" on a vtkPartitionedDataSet of images = "Volume", each partition skipped.
    bvhv_pv_test(bvhv_pv_partitioned${_hw} 300
      ${BVHV_PVBATCH} ${_py}/TestPartitioned.py --plugin ${_plugin} ${_common}
      --out ${_out}/partitioned${_hw} ${_pkg})
    list(APPEND _tests bvhv_pv_statistics${_hw} bvhv_pv_override${_hw} bvhv_pv_partitioned${_hw})
  endif()
  if(_hw)
    set_property(TEST ${_tests} APPEND PROPERTY ENVIRONMENT "BVHV_GL_CLASS=hardware")
  endif()
endforeach()

# Distributed: mpirun -np 1|2 pvbatch (IceT), a 2-rank pvserver + pvpython;
# --strict: 2-rank = 1-rank within 2/255 with FXAA off (see README).
if(BVHV_MPIRUN AND BVHV_PVSERVER)
  bvhv_pv_test(bvhv_pv_distributed 600
    ${Python3_EXECUTABLE} ${_py}/TestDistributed.py --plugin ${_plugin} ${_common}
    --out ${_out}/distributed --ranks 2 --mpirun ${BVHV_MPIRUN} --pvbatch ${BVHV_PVBATCH}
    --pvpython ${BVHV_PVPYTHON} --pvserver ${BVHV_PVSERVER} --strict)
  set_property(TEST bvhv_pv_distributed APPEND PROPERTY LABELS "mpi")
  if(BVHV_WRAP_PYTHON)
    set_property(TEST bvhv_pv_distributed APPEND PROPERTY ENVIRONMENT
      "BVHV_PYTHON_PACKAGE_DIR=${CMAKE_BINARY_DIR}/${BVHV_PYTHON_DESTINATION}")
  endif()
endif()

# The GUI under Xvfb: "BVH Volume" chosen in the Properties panel, screenshot
# of the whole screen (out/gui/gui_screenshot.png).
if(BVHV_PARAVIEW)
  bvhv_pv_test(bvhv_pv_gui 300
    ${Python3_EXECUTABLE} ${_py}/TestGui.py --paraview ${BVHV_PARAVIEW} --plugin ${_plugin}
    ${_common} --out ${_out}/gui)
  set_property(TEST bvhv_pv_gui APPEND PROPERTY ENVIRONMENT "BVHV_XVFB_SCREEN=1600x1200x24")
  set_property(TEST bvhv_pv_gui APPEND PROPERTY LABELS "gui")
endif()
