find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' own code (set-up and assertions) compiles at -Og in Release: at
# -O3 it was 45 % of the build's compiling, at -Og a third less (GCC 12's -O1
# warns falsely of array bounds in a string concatenation). What they test,
# the libraries and the executable, is built as shipped; the arithmetic is
# the same to the bit either way (no -ffast-math, no contraction).
function(shakebox_test_flags target)
  shakebox_warnings(${target})
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-Og>)
endfunction()

set(shakebox_test_definitions
    SHAKEBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHAKEBOX_BINARY="$<TARGET_FILE:shakebox>"
    SHAKEBOX_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")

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
  target_include_directories(${name}_objects PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_objects PUBLIC ${T_LIBS} GTest::gtest GTest::gtest_main
                                               OpenMP::OpenMP_CXX)
  target_compile_definitions(${name}_objects PRIVATE ${shakebox_test_definitions})
  target_precompile_headers(${name}_objects REUSE_FROM shakebox_test_pch)
  shakebox_test_flags(${name}_objects)
  add_executable(${name})
  target_link_libraries(${name} PRIVATE ${name}_objects)
  add_dependencies(${name} shakebox)
  if(T_THREADED)
    list(JOIN T_THREADED ":" threaded)
    gtest_discover_tests(${name} TEST_FILTER "${threaded}" WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 PROCESSORS 2)
    gtest_discover_tests(${name} TEST_FILTER "-${threaded}" WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600)
  endif()
endfunction()

# GoogleTest's headers are ~1.7 s of every test file's compile: parsed once, as
# a precompiled header every suite reuses. Its flags and definitions must be
# theirs (GCC falls back to the plain header where they differ; clang may
# stop), -fopenmp's _REENTRANT included: every suite links OpenMP.
add_library(shakebox_test_pch OBJECT common/test_pch.cpp)
target_link_libraries(shakebox_test_pch PUBLIC GTest::gtest OpenMP::OpenMP_CXX)
target_compile_definitions(shakebox_test_pch PRIVATE ${shakebox_test_definitions})
target_precompile_headers(shakebox_test_pch PRIVATE <gtest/gtest.h>)
shakebox_test_flags(shakebox_test_pch)

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output)
add_subdirectory(core)
add_subdirectory(traj)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(figures)
