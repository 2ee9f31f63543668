# Google Benchmark programs. Figures and commands: README.md, docs/simulation.md.
find_package(benchmark REQUIRED)
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE ink_planning ink_scene benchmark::benchmark)
target_compile_definitions(bench_planning PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Keep the benchmark from rotting: one very short run in the test suite (no timing asserted).
add_test(NAME bench_planning_smoke
         COMMAND bench_planning --benchmark_filter=anyangle/remove-obstacle$ --benchmark_min_time=0.001)

add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE ink_perception benchmark::benchmark)
add_test(NAME bench_perception_smoke COMMAND bench_perception --benchmark_filter=BM_Fusion --benchmark_min_time=0.001)
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE ink_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench_sim_smoke COMMAND bench_sim --benchmark_filter=BM_PhysicsStep --benchmark_min_time=0.001)
