add_executable(shakebox
  main.cpp
  progress.cpp
  suggest.cpp
  cmd_render_movie.cpp
  cmd_run.cpp
  cmd_analyze.cpp
  cmd_inspect.cpp
  cmd_render.cpp
  cmd_figures.cpp
  cmd_compare.cpp
  cmd_export.cpp
  cmd_repair.cpp
  compare_files.cpp
  compare_report.cpp
  cmd_study.cpp
  ranks.cpp
)
target_include_directories(shakebox PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shakebox PRIVATE shakebox::core shakebox::traj shakebox::analysis
                      shakebox::render shakebox::study shakebox::figures shakebox::lammps
                      shakebox::pool shakebox::version CLI11::CLI11 nlohmann_json::nlohmann_json)
shakebox_warnings(shakebox)
# CLI11 2.1 (Debian 12) is header-only: every file that includes it compiles
# all of its inline code again (~9 s per file in Release, 25-45 s under the
# sanitizers). One translation unit for the whole app compiles it once.
set_target_properties(shakebox PROPERTIES UNITY_BUILD ON
                                          RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
