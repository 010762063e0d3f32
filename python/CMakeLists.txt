# The Python module `shakebox` (pybind11): a package in build/python/shakebox
# whose compiled part, _shakebox, binds the engine's run API (core/run.h), the
# Simulation, the trajectory reader and the analysis. Built against Debian's
# /usr/bin/python3 (SHAKEBOX_PYTHON), never an interpreter found first on PATH
# (a pyenv build there does not see Debian's numpy or pytest).
set(SHAKEBOX_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python interpreter the module is built for and its tests run with")
set(Python_EXECUTABLE ${SHAKEBOX_PYTHON} CACHE FILEPATH "" FORCE)
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(SHAKEBOX_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output/python)
pybind11_add_module(_shakebox NO_EXTRAS
  module.cpp
  convert.cpp
  bind_run.cpp
  bind_trajectory.cpp
  bind_analysis.cpp
)
target_include_directories(_shakebox PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_shakebox PRIVATE shakebox::core shakebox::traj shakebox::analysis
                      shakebox::version tomlplusplus::tomlplusplus)
shakebox_warnings(_shakebox)
set_target_properties(_shakebox PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SHAKEBOX_PYTHON_DIR}/shakebox)

# The package's pure-Python files, copied beside the compiled module at every build.
set(package_files __init__.py analysis.py)
foreach(f ${package_files})
  add_custom_command(TARGET _shakebox POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/shakebox/${f}
                             ${SHAKEBOX_PYTHON_DIR}/shakebox/${f})
endforeach()

if(SHAKEBOX_BUILD_TESTS)
  # One ctest entry per test file, run by pytest with the built module first
  # on the path; SHAKEBOX_BINARY lets the tests compare with the CLI.
  file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${test_files})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${SHAKEBOX_PYTHON} -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_BINARY_DIR}/test-output/python/${name} ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${SHAKEBOX_PYTHON_DIR};SHAKEBOX_BINARY=$<TARGET_FILE:shakebox>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # Two threads spin while they wait for each other: two cores to themselves
  # (as THREADED in tests/core).
  set_tests_properties(python.test_threads PROPERTIES PROCESSORS 2)
endif()
