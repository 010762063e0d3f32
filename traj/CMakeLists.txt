add_library(shakebox_traj box_frame.cpp contact_series.cpp copy.cpp cut_file_driver.cpp reader.cpp record.cpp
            repair.cpp sync_to_disk.cpp writer.cpp xdmf.cpp hdf5_util.cpp)
add_library(shakebox::traj ALIAS shakebox_traj)
target_include_directories(shakebox_traj PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(shakebox_traj SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(shakebox_traj PUBLIC shakebox::files PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB
                      shakebox::version)
target_compile_definitions(shakebox_traj PRIVATE ${HDF5_DEFINITIONS})
shakebox_warnings(shakebox_traj)
