# Ensembles and parameter studies: the shared planner (plan.h: wanted runs ->
# jobs with dependencies, costs and cache files), an executor on this
# machine (pool.h), and `shakebox study`'s file (spec.h), cases (cases.h),
# measurements (measure.h), statistics (stats.h), results (results.h) and
# outputs (write.h, report.h, draw.h). figures builds on it; it builds on
# core, traj, analysis and render.
add_library(shakebox_study STATIC
  cases.cpp
  draw.cpp
  measure.cpp
  number_text.cpp
  plan.cpp
  plan_text.cpp
  report.cpp
  beyond.cpp
  pool.cpp
  results.cpp
  spec.cpp
  stats.cpp
  write.cpp
)
add_library(shakebox::study ALIAS shakebox_study)
target_include_directories(shakebox_study PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(shakebox_study SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(shakebox_study PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(shakebox_study PUBLIC shakebox::core shakebox::traj shakebox::analysis
                      shakebox::render PRIVATE tomlplusplus::tomlplusplus shakebox::version
                      Threads::Threads ${HDF5_C_LIBRARIES})
shakebox_warnings(shakebox_study)
