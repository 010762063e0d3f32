find_package(GTest REQUIRED)
include(GoogleTest)

# How every test file compiles, for the suites' objects and the precompiled
# header they share alike: its flags and definitions must be theirs (GCC
# falls back to the plain header where they differ; clang may stop),
# -fopenmp's _REENTRANT included, so every suite links OpenMP. What a suite
# adds (HDF5's definitions, its libraries' usage) must leave them so.
# The tests' own code (set-up and assertions) compiles at -Og in Release: at
# -O3 it was 45 % of the build's compiling, at -Og a third less (GCC 12's -O1
# warns falsely of array bounds in a string concatenation). What they test,
# the libraries and the executable, is built as shipped; the arithmetic is
# the same to the bit either way (no -ffast-math, no contraction).
function(shakebox_test_compile target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC GTest::gtest OpenMP::OpenMP_CXX)
  target_compile_definitions(${target} PRIVATE
    SHAKEBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHAKEBOX_BINARY="$<TARGET_FILE:shakebox>"
    SHAKEBOX_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  shakebox_warnings(${target})
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-Og>)
endfunction()

# GoogleTest's headers are ~1.7 s of every test file's compile: parsed once, as
# a precompiled header every suite reuses.
add_library(shakebox_test_pch OBJECT common/test_pch.cpp)
shakebox_test_compile(shakebox_test_pch)
target_precompile_headers(shakebox_test_pch PRIVATE <gtest/gtest.h>)

# One test executable per module; tests mirror the source tree. THREADED:
# gtest patterns of the tests that run two or more threads (or time a
# two-thread run); ctest gives each of them two cores to itself. Beside
# another test their threads wait on each other's time slices: 1-5 s alone,
# up to 26 s so.
function(shakebox_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;THREADED" ${ARGN})
  # The sources compile as an object library, beside the shakebox executable
  # rather than after it: only the test executable, which runs it, waits.
  add_library(${name}_objects OBJECT ${T_SOURCES})
  shakebox_test_compile(${name}_objects)
  target_link_libraries(${name}_objects PUBLIC ${T_LIBS} GTest::gtest_main)
  target_precompile_headers(${name}_objects REUSE_FROM shakebox_test_pch)
  add_executable(${name})
  target_link_libraries(${name} PRIVATE ${name}_objects)
  add_dependencies(${name} shakebox)
  set(discover ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  if(T_THREADED)
    list(JOIN T_THREADED ":" threaded)
    gtest_discover_tests(${discover} TEST_FILTER "${threaded}" PROPERTIES TIMEOUT 600 PROCESSORS 2)
    gtest_discover_tests(${discover} TEST_FILTER "-${threaded}" PROPERTIES TIMEOUT 600)
  else()
    gtest_discover_tests(${discover} PROPERTIES TIMEOUT 600)
  endif()
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output)
add_subdirectory(core)
add_subdirectory(traj)
add_subdirectory(lammps)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(study)
add_subdirectory(figures)
add_subdirectory(pool)
add_subdirectory(app)
add_subdirectory(reliability)
if(SHAKEBOX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
