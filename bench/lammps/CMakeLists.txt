# The LAMMPS cross-check's glue tool (bench/lammps/README.md): shakebox frames
# to LAMMPS data files, and the compared quantities from both engines' output.
add_executable(shakebox_lammps shakebox_lammps.cpp)
target_link_libraries(shakebox_lammps PRIVATE shakebox::traj shakebox::lammps)
shakebox_warnings(shakebox_lammps)
