add_library(ink_util
  log.cpp
  atomic_file.cpp
  png.cpp
  json_shape.cpp
  json_text.cpp
  csv_file.cpp
)
add_library(ink::util ALIAS ink_util)
target_include_directories(ink_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_util PRIVATE ZLIB::ZLIB)
