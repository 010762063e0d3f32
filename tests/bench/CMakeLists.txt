# build/bench/shakebox-bench through the real executable: its JSON (read with
# nlohmann::json), its table and its refusals. Every test times runs, some on
# two threads: all get both cores (THREADED).
find_package(nlohmann_json 3 REQUIRED)
shakebox_test(bench_tests
  SOURCES bench_test.cpp
  LIBS nlohmann_json::nlohmann_json
  THREADED BenchTool.*)
target_compile_definitions(bench_tests_objects PRIVATE
  SHAKEBOX_BENCH_BINARY="$<TARGET_FILE:shakebox-bench>")
add_dependencies(bench_tests shakebox-bench)
