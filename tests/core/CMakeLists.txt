shakebox_test(core_tests
  SOURCES contact_test.cpp collision_test.cpp gear_test.cpp neighbor_test.cpp packing_test.cpp
          config_test.cpp initial_csv_test.cpp pair_order_test.cpp memory_order_test.cpp
          pair_kernel_test.cpp shared_prefix_test.cpp flight_scheduler_test.cpp
          run_cli_test.cpp energy_audit_test.cpp resume_test.cpp
          contacts_test.cpp periodic_test.cpp
          cli_habits_test.cpp
  LIBS shakebox::core shakebox::traj
  THREADED PairOrder.* StepsInFlight.* FlightScheduler.* Advance.* TouchingPairs.* RunCommand.OneAndTwoThreadsGiveIdenticalBytes
           RunCommand.MoreThreadsThanCpusRunOnOnePerCpu
           PeriodicEngine.StepsInFlightAndThreadsGiveTheBytesOfOneStepAtATime
           PeriodicEngine.OneAndTwoThreadsGiveIdenticalBytes PeriodicNeighbors.* Shapes/PeriodicNeighbors.*)
# contacts_test compares trajectories dataset by dataset.
target_include_directories(core_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(core_tests_objects PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(core_tests PRIVATE ${HDF5_C_LIBRARIES})

# Bad inputs of every kind through the executable; writes foreign HDF5 files.
shakebox_test(bad_input_tests
  SOURCES bad_input_catalogue_test.cpp
  LIBS shakebox::core ${HDF5_C_LIBRARIES})
target_include_directories(bad_input_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(bad_input_tests_objects PRIVATE ${HDF5_DEFINITIONS})
