shakebox_test(core_tests
  SOURCES contact_test.cpp collision_test.cpp gear_test.cpp neighbor_test.cpp packing_test.cpp
          config_test.cpp initial_csv_test.cpp
          run_cli_test.cpp energy_audit_test.cpp resume_test.cpp
  LIBS shakebox::core shakebox::traj)
