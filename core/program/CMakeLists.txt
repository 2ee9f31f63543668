# Drawing plan -> machine program (G-code), validation, hashing. Plain C++17, no Qt.
add_library(ink_program
  sha256.cpp
  drawing_plan.cpp
  scene_replay.cpp
  plan_io.cpp
  machine_program.cpp
  gcode_writer.cpp
  plan_validation.cpp
  plan_builder.cpp
  program_export.cpp
)
add_library(ink::program ALIAS ink_program)
target_include_directories(ink_program PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_program PUBLIC ink_scene ink_terrain ink_planning ink_util
  PRIVATE nlohmann_json::nlohmann_json)
