# The study suite: statistics against hand-computed values, the shared
# planner, the study file and every bad input, and `shakebox study` end to
# end on a tiny box; --check and compare on small studies of a real box.
shakebox_test(study_tests
  SOURCES
    beyond_test.cpp
    cases_test.cpp
    check_test.cpp
    cli_test.cpp
    plan_test.cpp
    spec_test.cpp
    stats_test.cpp
  LIBS shakebox::study nlohmann_json::nlohmann_json)
# The end-to-end test reads summary.h5 with analysis/h5.h.
target_include_directories(study_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(study_tests PRIVATE ${HDF5_C_LIBRARIES})
