# inkstudio: the desktop app. Wiring only: main.cpp and a MainWindow that composes widgets/.
# The window is a small library so the GUI tests can drive it (tests/widgets/test_main_window).
add_library(inkstudio_window STATIC main_window.cpp)
set_target_properties(inkstudio_window PROPERTIES AUTOMOC ON)
target_link_libraries(inkstudio_window PUBLIC ink_widgets)
add_executable(inkstudio main.cpp)
target_link_libraries(inkstudio PRIVATE inkstudio_window)
install(TARGETS inkstudio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
