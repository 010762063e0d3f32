# Micro-benchmarks of the engine's kernels; `shakebox bench` measures whole
# steps of the paper scenario. Run: build/bench/shakebox_micro
find_package(benchmark REQUIRED)
add_executable(shakebox_micro micro.cpp)
target_link_libraries(shakebox_micro PRIVATE shakebox::core benchmark::benchmark)
shakebox_warnings(shakebox_micro)

# LAMMPS cross-check tool: build/bench/lammps/shakebox_lammps (bench/lammps/README.md)
add_subdirectory(lammps)
