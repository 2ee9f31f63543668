find_package(benchmark REQUIRED)
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE ink_planning ink_scene benchmark::benchmark)
target_compile_definitions(bench_planning PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Keep the benchmark from rotting: one very short run in the test suite (no timing asserted).
add_test(NAME bench_planning_smoke
         COMMAND bench_planning --benchmark_filter=anyangle/remove-obstacle$ --benchmark_min_time=0.001)
