# The subcommands of app/ that have no module of their own, end to end through
# the built executable: `shakebox compare` (and `figures --check`).
shakebox_test(app_tests
  SOURCES
    compare_cli_test.cpp
    compare_runs_test.cpp
  LIBS shakebox::analysis shakebox::render nlohmann_json::nlohmann_json)
