# Measurements of SPEC §5 on trajectories (never the engine: data flow is
# core -> trajectory file -> analysis). Pure functions on plain data
# (strobe.h, velocity_field.h, flux.h, intruder.h, force_ring.h, ramp.h,
# coarse_grain.h with Eigen's 2x2 tensors), a
# loader from traj::Reader (load.h), the driver (analyze.h) and the analysis
# file (results.h, results_io.h).
add_library(shakebox_analysis
  stats.cpp
  cg_kernel.cpp
  coarse_grain.cpp
  fields.cpp
  strobe.cpp
  velocity_field.cpp
  flux.cpp
  intruder.cpp
  rise_speed.cpp
  force_ring.cpp
  ramp.cpp
  rolls.cpp
  h5.cpp
  descriptions.cpp
  results_io.cpp
  load.cpp
  analyze.cpp
  summary.cpp
  consistency.cpp
  compare_results.cpp
  summary_table.cpp
)
add_library(shakebox::analysis ALIAS shakebox_analysis)
target_include_directories(shakebox_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(shakebox_analysis SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(shakebox_analysis PUBLIC shakebox::traj Eigen3::Eigen PRIVATE ${HDF5_C_LIBRARIES} shakebox::version)
target_compile_definitions(shakebox_analysis PRIVATE ${HDF5_DEFINITIONS})
shakebox_warnings(shakebox_analysis)
