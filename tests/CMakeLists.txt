find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module; tests mirror the source tree.
function(shakebox_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SHAKEBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHAKEBOX_BINARY="$<TARGET_FILE:shakebox>"
    SHAKEBOX_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  shakebox_warnings(${name})
  add_dependencies(${name} shakebox)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output)
add_subdirectory(core)
add_subdirectory(traj)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(figures)
