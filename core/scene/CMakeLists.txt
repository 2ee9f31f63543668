add_library(ink_scene
  scene.cpp
  scene_io.cpp
  scene_validation.cpp
  scene_parameters.cpp
  geometry2d.cpp
  task_generator.cpp
  action_list.cpp

)
add_library(ink::scene ALIAS ink_scene)
target_include_directories(ink_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_scene PUBLIC ink_util PRIVATE nlohmann_json::nlohmann_json)
