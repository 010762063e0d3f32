# The LAMMPS module (lammps/): frame steps against real shakebox runs, the
# export's files, and the readers on a dump that Debian 12's LAMMPS wrote
# from an exported deck (fixtures/, remade by fixtures/make-fixtures; CI has
# no LAMMPS: scripts/check-lammps runs the real round trip).
find_package(ZLIB REQUIRED)
shakebox_test(lammps_tests
  SOURCES frame_steps_test.cpp export_test.cpp dump_test.cpp import_test.cpp
  LIBS shakebox::lammps shakebox::core shakebox::traj ${HDF5_C_LIBRARIES} ZLIB::ZLIB)
target_include_directories(lammps_tests_objects SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
