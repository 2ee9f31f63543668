# inkstudio: the desktop app. Wiring only: main.cpp and a MainWindow that composes widgets/.
add_executable(inkstudio main.cpp main_window.cpp)
set_target_properties(inkstudio PROPERTIES AUTOMOC ON)
target_link_libraries(inkstudio PRIVATE ink_widgets)
target_compile_definitions(inkstudio PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
