add_library(ink_terrain terrain.cpp)
add_library(ink::terrain ALIAS ink_terrain)
target_include_directories(ink_terrain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_terrain PUBLIC ink_scene)
