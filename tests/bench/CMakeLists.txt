# Google Benchmark programs (not run by ctest). Figures and commands: docs/simulation.md.
find_package(benchmark REQUIRED)
add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE ink_perception benchmark::benchmark)
