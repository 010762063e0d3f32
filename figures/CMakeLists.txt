# The figures pipeline: recipes (recipes/*.toml) and profiles (profiles/*.toml)
# become runs, analyses, figures and report.md.
add_library(shakebox_figures STATIC
  claims.cpp
  ensemble.cpp
  draw.cpp
  plan.cpp
  report.cpp
  scan.cpp
  stress_ring.cpp
  study.cpp
)
add_library(shakebox::figures ALIAS shakebox_figures)
target_include_directories(shakebox_figures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shakebox_figures PUBLIC shakebox::core shakebox::analysis shakebox::render
                      shakebox::study
                      PRIVATE tomlplusplus::tomlplusplus shakebox::version Threads::Threads)
target_compile_definitions(shakebox_figures PUBLIC
  SHAKEBOX_FIGURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
shakebox_warnings(shakebox_figures)
