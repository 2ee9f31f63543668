find_package(CLI11 CONFIG REQUIRED)
add_executable(inkctl main.cpp cli.cpp cmd_scene.cpp cmd_sim.cpp cmd_hw.cpp cmd_program.cpp cmd_learn.cpp)
target_include_directories(inkctl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(inkctl PRIVATE ink_learning ink_sim ink_perception ink_planning ink_scene ink_program ink_hw
                                     nlohmann_json::nlohmann_json CLI11::CLI11)
install(TARGETS inkctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
