# GUI tests (gtest + one QApplication per binary, offscreen platform; see qt_app_environment.cpp).
function(ink_add_widget_test name)
  ink_add_test(${name} SOURCES ${ARGN} qt_app_environment.cpp LIBS ink_widgets Qt6::Test)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()
ink_add_widget_test(test_job_runner test_job_runner.cpp)
ink_add_widget_test(test_scene_editor test_scene_editor.cpp)
ink_add_widget_test(test_live_planning test_live_planning.cpp)
ink_add_widget_test(test_heightmap_view test_heightmap_view.cpp)
ink_add_widget_test(test_simulation_panel test_simulation_panel.cpp)
ink_add_widget_test(test_generate_task_dialog test_generate_task_dialog.cpp)

# The main window holds the 3D view (a QOpenGLWidget), which Qt's offscreen platform cannot
# composite: its tests and the app's smoke test run on Xvfb (Mesa's software GL), one X server
# at a time (RESOURCE_LOCK: parallel `xvfb-run -a` can race for a display number).
find_program(INK_XVFB_RUN xvfb-run REQUIRED)
set(INK_XVFB ${INK_XVFB_RUN} -a -s "-screen 0 1600x1000x24")
add_executable(test_main_window test_main_window.cpp qt_app_environment.cpp)
target_include_directories(test_main_window PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_main_window PRIVATE inkstudio_window ink_widgets Qt6::Test
                                               GTest::gtest GTest::gtest_main)
target_compile_definitions(test_main_window PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(test_main_window PROPERTIES CROSSCOMPILING_EMULATOR "${INK_XVFB}")
gtest_discover_tests(test_main_window DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1")

# The app itself starts on the shipped scene, survives a file that does not load, and closes.
add_test(NAME inkstudio_smoke
  COMMAND ${INK_XVFB} bash ${CMAKE_CURRENT_SOURCE_DIR}/inkstudio_smoke_test.sh
          $<TARGET_FILE:inkstudio> ${PROJECT_SOURCE_DIR}/scenes
          ${CMAKE_CURRENT_BINARY_DIR}/inkstudio_smoke)
set_tests_properties(inkstudio_smoke PROPERTIES TIMEOUT 120 RESOURCE_LOCK xvfb
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1")

# QtTest widget tests (QTEST_MAIN binaries). Offscreen platform; the 3D view needs OpenGL, so it runs under xvfb-run
# with Mesa's software rasterizer.
function(ink_add_qtest name)
  cmake_parse_arguments(T "XVFB" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE ${T_LIBS} Qt6::Test)
  target_compile_definitions(${name} PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_XVFB)
    add_test(NAME ${name} COMMAND ${INK_XVFB} $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1"
                         TIMEOUT 300 RESOURCE_LOCK xvfb)
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
  endif()
endfunction()

ink_add_qtest(test_plan_dock SOURCES test_plan_dock.cpp LIBS ink_widgets)
ink_add_qtest(test_hardware_dock SOURCES test_hardware_dock.cpp LIBS ink_widgets)
ink_add_qtest(test_view3d XVFB SOURCES test_view3d.cpp LIBS ink_widgets)

# A window with the 3D panel, the plan dock and the hardware dock on the real-world scene, for
# looking at them and for screenshots (docs/screenshots): not a test, not part of the app.
add_executable(operator_screens operator_screens.cpp)
set_target_properties(operator_screens PROPERTIES AUTOMOC ON)
target_link_libraries(operator_screens PRIVATE ink_widgets Qt6::Test)
target_compile_definitions(operator_screens PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Policy tab trains a tiny checkpoint in each test process (LibTorch: passive OpenMP wait).
add_executable(test_policy_tab test_policy_tab.cpp qt_app_environment.cpp)
target_include_directories(test_policy_tab PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_policy_tab PRIVATE ink_widgets Qt6::Test GTest::gtest GTest::gtest_main)
target_compile_definitions(test_policy_tab PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_policy_tab DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# The Training dock trains, stops, resumes and evaluates tiny policies (torch on 2 threads:
# OpenMP's passive wait, like the learning tests).
ink_add_qtest(test_training_dock SOURCES test_training_dock.cpp LIBS ink_widgets)
set_tests_properties(test_training_dock PROPERTIES
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OMP_WAIT_POLICY=PASSIVE")

# The Training dock alone in a window, for looking at it and for screenshots (docs/screenshots).
add_executable(training_harness training_harness.cpp)
target_link_libraries(training_harness PRIVATE ink_widgets)
target_compile_definitions(training_harness PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
