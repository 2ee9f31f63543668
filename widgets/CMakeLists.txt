# Qt Widgets panels and views of the desktop app (DESIGN.md "The desktop app"). One class per
# panel; they call core and hw for everything (no parsing, planning or G-code here).
add_library(ink_widgets STATIC
  plan_dock.cpp
  hardware_dock.cpp
  gl_mesh.cpp
  view3d.cpp
)
set_target_properties(ink_widgets PROPERTIES AUTOMOC ON)
target_include_directories(ink_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ink_widgets PRIVATE INK_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
target_link_libraries(ink_widgets PUBLIC Qt6::Widgets Qt6::Gui Qt6::OpenGL Qt6::OpenGLWidgets
                                         Qt6::SerialPort ink_program ink_hw ink_sim ink_perception
                                         ink_planning ink_scene ink_terrain ink_util
                                  PRIVATE Qt6::Concurrent)
