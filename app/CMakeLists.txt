add_executable(shakebox
  main.cpp
  progress.cpp
  cmd_run.cpp
  cmd_bench.cpp
  cmd_analyze.cpp
  cmd_inspect.cpp
  cmd_render.cpp
  cmd_figures.cpp
)
target_include_directories(shakebox PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shakebox PRIVATE shakebox::core shakebox::traj shakebox::analysis
                      shakebox::render shakebox::figures shakebox::version CLI11::CLI11)
shakebox_warnings(shakebox)
set_target_properties(shakebox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
