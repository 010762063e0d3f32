# LAMMPS both ways (docs/interop.md): the export of a config as a LAMMPS deck,
# and LAMMPS dumps (text, gzip, dump h5md) read as shakebox trajectories.
find_package(ZLIB REQUIRED)
add_library(shakebox_lammps_io data_file.cpp deck.cpp export.cpp format.cpp frame_steps.cpp
            h5md_dump.cpp import.cpp text_dump.cpp)
add_library(shakebox::lammps ALIAS shakebox_lammps_io)
target_include_directories(shakebox_lammps_io PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(shakebox_lammps_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS}
                           ${HDF5_INCLUDE_DIRS})
target_link_libraries(shakebox_lammps_io PUBLIC shakebox::core
                      PRIVATE shakebox::traj ${HDF5_C_LIBRARIES} ZLIB::ZLIB shakebox::version)
target_compile_definitions(shakebox_lammps_io PRIVATE ${HDF5_DEFINITIONS})
shakebox_warnings(shakebox_lammps_io)
