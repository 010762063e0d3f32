# Issue 43: no data lost to a wrong path, a second writer or a doctored
# checkpoint; every wait interruptible. Through the real executable.
shakebox_test(reliability_tests
  SOURCES support.cpp outputs_test.cpp second_writer_test.cpp checksums_test.cpp
          load_checks_test.cpp interrupts_test.cpp sidecar_test.cpp minor_test.cpp
          schedule_test.cpp files_test.cpp soak_test.cpp
  LIBS shakebox::core shakebox::traj shakebox::files ${HDF5_C_LIBRARIES})
target_include_directories(reliability_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(reliability_tests_objects PRIVATE ${HDF5_DEFINITIONS})
