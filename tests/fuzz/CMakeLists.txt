# libFuzzer targets (clang only, -DSHAKEBOX_BUILD_FUZZ=ON; scripts/fuzz builds
# and runs them). The corpus lives in corpus/<target>/.
function(shakebox_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  shakebox_warnings(${name})
  # A short run on a copy of the corpus, visible to ctest in the fuzz build.
  add_test(NAME ${name}_short
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --run-only ${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name}_short PROPERTIES ENVIRONMENT
                       "FUZZ_SECONDS=10;FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}" TIMEOUT 300)
endfunction()

# The config parser: parseConfig on TOML text and --set overrides.
shakebox_fuzzer(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE shakebox::core)

# The H5MD reader and the analysis entry, on generated files (h5md_generator.h).
shakebox_fuzzer(fuzz_h5md fuzz_h5md.cpp)
target_include_directories(fuzz_h5md SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fuzz_h5md PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(fuzz_h5md PRIVATE shakebox::traj shakebox::analysis ${HDF5_C_LIBRARIES})

# The H5MD reader on the raw bytes of small valid files; HDF5 itself is not
# instrumented and may crash on such input (README in this folder).
shakebox_fuzzer(fuzz_h5md_bytes fuzz_h5md_bytes.cpp)
target_include_directories(fuzz_h5md_bytes SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS}
                                                         ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fuzz_h5md_bytes PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(fuzz_h5md_bytes PRIVATE shakebox::traj ${HDF5_C_LIBRARIES})
