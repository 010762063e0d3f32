# Analysis tests: synthetic data with answers known by hand (synthetic.h),
# one file per source file, and file-level tests through traj::Writer and the
# shakebox executable (trajectory_fixture.h, test_analyze_file.cpp).
shakebox_test(shakebox_analysis_tests
  SOURCES
    test_stats.cpp
    test_coarse_grain.cpp
    test_fields.cpp
    test_velocity_field.cpp
    test_flux.cpp
    test_intruder.cpp
    test_rise_speed.cpp
    test_force_ring.cpp
    test_ramp.cpp
    test_rolls.cpp
    test_results_io.cpp
    test_analyze_file.cpp
    test_consistency.cpp
    test_summary_table.cpp
    test_periodic_bands.cpp
  LIBS shakebox::analysis)
# The file-level tests build a foreign HDF5 file with analysis/h5.h.
target_include_directories(shakebox_analysis_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(shakebox_analysis_tests PRIVATE ${HDF5_C_LIBRARIES})
