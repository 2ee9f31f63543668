# Widget tests (QtTest). Offscreen platform; the 3D view needs OpenGL, so it runs under xvfb-run
# with Mesa's software rasterizer.
function(ink_add_widget_test name)
  cmake_parse_arguments(T "XVFB" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE ${T_LIBS} Qt6::Test)
  target_compile_definitions(${name} PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_XVFB)
    find_program(INK_XVFB_RUN xvfb-run)
    if(INK_XVFB_RUN)
      add_test(NAME ${name} COMMAND ${INK_XVFB_RUN} -a -s "-screen 0 1280x1024x24"
                                    $<TARGET_FILE:${name}>)
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1" TIMEOUT 300)
    else()
      message(STATUS "InkStudio: xvfb-run not found, ${name} is not registered")
    endif()
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
  endif()
endfunction()

ink_add_widget_test(test_plan_dock SOURCES test_plan_dock.cpp LIBS ink_widgets)
ink_add_widget_test(test_hardware_dock SOURCES test_hardware_dock.cpp LIBS ink_widgets)
ink_add_widget_test(test_view3d XVFB SOURCES test_view3d.cpp LIBS ink_widgets)

# A window with the 3D panel, the plan dock and the hardware dock on the real-world scene, for
# looking at them and for screenshots (docs/screenshots): not a test, not part of the app.
add_executable(app2_harness app2_harness.cpp)
set_target_properties(app2_harness PROPERTIES AUTOMOC ON)
target_link_libraries(app2_harness PRIVATE ink_widgets Qt6::Test)
target_compile_definitions(app2_harness PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
