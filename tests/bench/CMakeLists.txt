# Google Benchmark programs (not run by ctest). Figures and commands: docs/simulation.md.
find_package(benchmark REQUIRED)
add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE ink_perception benchmark::benchmark)
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE ink_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
