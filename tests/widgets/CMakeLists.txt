# GUI tests (gtest + one QApplication per binary, offscreen platform; see qt_app_environment.cpp).
function(ink_add_widget_test name)
  ink_add_test(${name} SOURCES ${ARGN} qt_app_environment.cpp LIBS ink_widgets Qt6::Test)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()
ink_add_widget_test(test_scene_editor test_scene_editor.cpp)
ink_add_widget_test(test_live_planning test_live_planning.cpp)
ink_add_widget_test(test_heightmap_view test_heightmap_view.cpp)
ink_add_widget_test(test_simulation_panel test_simulation_panel.cpp)
ink_add_widget_test(test_main_window test_main_window.cpp)
ink_add_widget_test(test_generate_task_dialog test_generate_task_dialog.cpp)
target_link_libraries(test_main_window PRIVATE inkstudio_window)

# The app itself starts on the shipped scene, survives a file that does not load, and closes.
add_test(NAME inkstudio_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inkstudio_smoke_test.sh $<TARGET_FILE:inkstudio>
          ${PROJECT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_BINARY_DIR}/inkstudio_smoke)
set_tests_properties(inkstudio_smoke PROPERTIES TIMEOUT 120)
