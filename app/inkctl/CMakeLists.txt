add_executable(inkctl main.cpp)
target_link_libraries(inkctl PRIVATE ink_scene)
