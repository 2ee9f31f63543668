cmake_minimum_required(VERSION 3.24)
project(InkStudio VERSION 0.1.0 LANGUAGES CXX C)

# InkStudio: scene -> terrain -> ink path -> reward, simulation, learning, hardware.
# Layout and dependency rules: see DESIGN.md (shared) and README.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(INK_CORE_ONLY "Build only core/ (no Qt anywhere) and its tests" OFF)
option(INK_BUILD_TESTS "Build unit tests" ON)
option(INK_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# Same floating-point results wherever the seeded generators run: no fused multiply-add.
add_compile_options(-ffp-contract=off)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
if(NOT INK_CORE_ONLY)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets SerialPort Concurrent
                                          Charts Test)
  add_subdirectory(hw)
  add_subdirectory(widgets)
  add_subdirectory(app)
endif()

if(INK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # ink_add_test(name SOURCES ... LIBS ...): one gtest executable registered with ctest.
  function(ink_add_test name)
    # TIMEOUT: seconds per test (default 600); lower for the worst-file tests, so that a return
    # to minutes fails instead of passing slowly (their times are reported by benchmarks).
    cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
    if(NOT T_TIMEOUT)
      set(T_TIMEOUT 600)
    endif()
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
  endfunction()
  add_subdirectory(tests)
endif()

message(STATUS "InkStudio: core only=${INK_CORE_ONLY} tests=${INK_BUILD_TESTS} "
               "benchmarks=${INK_BUILD_BENCHMARKS} build=${CMAKE_BUILD_TYPE}")
