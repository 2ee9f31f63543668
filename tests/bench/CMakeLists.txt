# Google Benchmark programs (INK_BUILD_BENCHMARKS). Not run by ctest; figures in docs/hardware.md.
find_package(benchmark REQUIRED)
if(NOT INK_CORE_ONLY)
  add_executable(bench_streaming bench_streaming.cpp)
  target_link_libraries(bench_streaming PRIVATE ink_hw benchmark::benchmark)
endif()
