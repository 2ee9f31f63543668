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

include(GNUInstallDirs)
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

# Install: bin/inkstudio and bin/inkctl (app/), share/inkstudio/{robots,scenes,docs}
# (found relative to the executables: core/util/resources.h), the desktop entry, icon and
# AppStream metainfo, the licence. `cpack -G DEB` in the build folder makes a Debian package.
if(NOT INK_CORE_ONLY)
  set(ink_share ${CMAKE_INSTALL_DATADIR}/inkstudio)
  install(DIRECTORY resources/robots DESTINATION ${ink_share})
  install(DIRECTORY scenes docs DESTINATION ${ink_share})
  install(FILES resources/desktop/io.github.inkstudio.InkStudio.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES resources/desktop/io.github.inkstudio.InkStudio.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES resources/desktop/io.github.inkstudio.InkStudio.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/inkstudio)

  set(CPACK_GENERATOR DEB)
  set(CPACK_PACKAGE_NAME inkstudio)
  set(CPACK_PACKAGE_VENDOR "The InkStudio developers")
  set(CPACK_PACKAGE_CONTACT "The InkStudio developers <inkstudio@localhost>")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
      "robot workspace rearrangement and conductive-ink circuit drawing")
  set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
      "Desktop app (inkstudio) and CLI (inkctl): scene authoring, 3D ink path planning,\n Bullet simulation, Transporter policies, plan approval and GRBL streaming.")
  set(CPACK_DEBIAN_PACKAGE_SECTION science)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: the Debian runtime packages it links
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
  include(CPack)
endif()

message(STATUS "InkStudio: core only=${INK_CORE_ONLY} tests=${INK_BUILD_TESTS} "
               "benchmarks=${INK_BUILD_BENCHMARKS} build=${CMAKE_BUILD_TYPE}")
