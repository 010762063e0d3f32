# Measurement harnesses beside the product (docs/speed.md).
find_package(benchmark REQUIRED)

# build/bench/shakebox-bench: whole-step throughput on the paper scenario.
add_executable(shakebox-bench shakebox_bench.cpp scenario.cpp memory.cpp table.cpp)
target_include_directories(shakebox-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shakebox-bench PRIVATE shakebox::core shakebox::analysis
                      benchmark::benchmark CLI11::CLI11)
shakebox_warnings(shakebox-bench)

# build/bench/shakebox_micro: the engine's kernels.
add_executable(shakebox_micro micro.cpp)
target_link_libraries(shakebox_micro PRIVATE shakebox::core benchmark::benchmark)
shakebox_warnings(shakebox_micro)

# LAMMPS cross-check tool: build/bench/lammps/shakebox_lammps (bench/lammps/README.md)
add_subdirectory(lammps)
