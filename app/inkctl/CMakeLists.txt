add_executable(inkctl main.cpp cmd_scene.cpp)
target_include_directories(inkctl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(inkctl PRIVATE ink_planning ink_scene nlohmann_json::nlohmann_json)
