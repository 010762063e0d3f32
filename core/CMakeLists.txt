add_library(shakebox_core STATIC
  checkpoint.cpp
  config.cpp
  drive.cpp
  gear.cpp
  initial_checks.cpp
  initial_csv.cpp
  neighbor.cpp
  packing.cpp
  rng.cpp
  run.cpp
  run_files.cpp
  run_output.cpp
  schedule.cpp
  settle.cpp
  memory_order.cpp
  pair_kernel.cpp
  cpu.cpp
  simulation.cpp
  simulation_pairs.cpp
  simulation_contacts.cpp
  frame_contacts.cpp
  simulation_pipeline.cpp
  shared_prefix.cpp
)
add_library(shakebox::core ALIAS shakebox_core)
target_include_directories(shakebox_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shakebox_core PUBLIC shakebox::traj OpenMP::OpenMP_CXX
                      PRIVATE tomlplusplus::tomlplusplus shakebox::version)
shakebox_warnings(shakebox_core)
