shakebox_test(traj_tests
  SOURCES trajectory_test.cpp cut_short_test.cpp repair_test.cpp xdmf_test.cpp
  LIBS shakebox::traj ${HDF5_C_LIBRARIES})
target_include_directories(traj_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
