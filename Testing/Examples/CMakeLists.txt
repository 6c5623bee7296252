# The examples run as a user runs them (README's main job, on a small
# window and the stent): both mappers, their difference printed, a non-zero
# exit above --max-diff or on any error.
set(out "${CMAKE_CURRENT_BINARY_DIR}")
if(TARGET bvhv_example)
  add_test(NAME Examples.Cxx COMMAND bvhv_example "${BVHV_DATA_DIR}/stent.mha"
    --size 128 --frames 2 --png "${out}/bvhv_example.png")
  set_tests_properties(Examples.Cxx PROPERTIES LABELS "rendering" TIMEOUT 300)
endif()
if(BVHV_WRAP_PYTHON AND BVHV_BUILD_EXAMPLES)
  add_test(NAME Examples.RenderPng COMMAND "${Python3_EXECUTABLE}"
    "${PROJECT_SOURCE_DIR}/Examples/render_png.py" --volume "${BVHV_DATA_DIR}/stent.mha"
    --size 128 --frames 2 --out "${out}/render_png" --max-diff 0)
  set_tests_properties(Examples.RenderPng PROPERTIES LABELS "python;rendering" TIMEOUT 300
    ENVIRONMENT "${BVHV_PYTHON_TEST_ENV}")
endif()
