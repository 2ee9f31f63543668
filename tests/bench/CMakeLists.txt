# Google Benchmark programs (INK_BUILD_BENCHMARKS). Each gets one very short smoke run in ctest
# (no timing asserted) so it cannot rot; figures come from full runs (docs/).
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
# send --print on the heaviest plans within the limits (docs/hardware.md).
add_executable(bench_program bench_program.cpp)
target_link_libraries(bench_program PRIVATE ink_program benchmark::benchmark)
target_include_directories(bench_program PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME bench_program_smoke COMMAND bench_program --benchmark_filter=moves)
if(NOT INK_CORE_ONLY)
  # Streaming throughput against the emulator (docs/hardware.md).
  add_executable(bench_streaming bench_streaming.cpp)
  target_link_libraries(bench_streaming PRIVATE ink_hw benchmark::benchmark)
  add_test(NAME bench_streaming_smoke
           COMMAND bench_streaming --benchmark_filter=CharacterCounting/5000/0 --benchmark_min_time=0.001)
endif()
# Transporter timings (docs/learning.md); the smoke run is the quick-profile inference.
add_executable(bench_learning bench_learning.cpp)
target_link_libraries(bench_learning PRIVATE ink_learning benchmark::benchmark)
add_test(NAME bench_learning_smoke
         COMMAND bench_learning --benchmark_filter=BM_Inference/quick:1 --benchmark_min_time=0.001)
set_tests_properties(bench_learning_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
if(NOT INK_CORE_ONLY)
  # Frame rate of the 3D view (a plain program: run it under xvfb-run, docs/app-operator.md).
  add_executable(bench_view3d bench_view3d.cpp)
  target_link_libraries(bench_view3d PRIVATE ink_widgets)
  target_compile_definitions(bench_view3d PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # GUI thread stalls and re-plan latency during a synthesized drag (docs/app.md).
  add_executable(bench_live_planning bench_live_planning.cpp)
  target_link_libraries(bench_live_planning PRIVATE ink_widgets Qt6::Test)
  target_compile_definitions(bench_live_planning PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME bench_live_planning_smoke COMMAND bench_live_planning --seconds 0.2)
  set_tests_properties(bench_live_planning_smoke PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen)
endif()
