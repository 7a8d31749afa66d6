# tests/python: the Python module (python/) under pytest, against the CLI. When the module was wanted but
# pybind11 or NumPy is missing, the entry fails saying so (nothing is skipped).
if(WEAVE_PYTHON_MISSING)
  add_test(NAME "python: the module compiles, checks and runs as the CLI does (pytest)"
           COMMAND ${CMAKE_COMMAND} -E echo "pybind11-dev or python3-numpy is not installed: run scripts/bootstrap")
  set_tests_properties("python: the module compiles, checks and runs as the CLI does (pytest)" PROPERTIES WILL_FAIL ON)
  return()
endif()
add_test(NAME "python: the module compiles, checks and runs as the CLI does (pytest)"
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties("python: the module compiles, checks and runs as the CLI does (pytest)" PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WEAVE_EXE=$<TARGET_FILE:weave>;WEAVE_SOURCE_ROOT=${PROJECT_SOURCE_DIR}")
