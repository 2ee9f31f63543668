add_library(ink_util
  log.cpp
  atomic_file.cpp
  png.cpp
  json_shape.cpp
  json_text.cpp
  csv_file.cpp
  resources.cpp
  version_json.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
)
add_library(ink::util ALIAS ink_util)
target_include_directories(ink_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_util PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
# The source tree, for a run from the build tree (resources.h: the installed share/ first).
target_compile_definitions(ink_util PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# version.cpp: the project version and the git commit, refreshed at every build.
add_custom_target(ink_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -P ${PROJECT_SOURCE_DIR}/tools/cmake/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "version: git describe")
add_dependencies(ink_util ink_version)
