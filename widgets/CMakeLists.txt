# Qt Widgets panels and views of the desktop app (DESIGN.md "The desktop app"). One class per
# panel; they call core and hw for everything (no parsing, planning or G-code here).
add_library(ink_widgets STATIC
  job_runner.cpp
  scene_edit.cpp
  scene_document.cpp
  live_planner.cpp
  scene_view.cpp
  scene_editor.cpp
  properties_panel.cpp
  number_field.cpp
  validation_panel.cpp
  log_panel.cpp
  heightmap_view.cpp
  simulation_panel.cpp
  simulation_session.cpp
  generate_task_dialog.cpp
  plan_dock.cpp
  hardware_dock.cpp
  gl_mesh.cpp
  view3d.cpp
  policy_canvas.cpp
  place_view.cpp
  pick_view.cpp
  policy_episode.cpp
  policy_tab.cpp
  loss_chart.cpp
  training_dock.cpp
)
set_target_properties(ink_widgets PROPERTIES AUTOMOC ON)
target_include_directories(ink_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_widgets PUBLIC Qt6::Widgets Qt6::Gui Qt6::OpenGL Qt6::OpenGLWidgets
                                         Qt6::SerialPort ink_program ink_hw ink_sim ink_perception
                                         ink_planning ink_scene ink_terrain ink_util ink_learning
                                         Qt6::Charts)
