ink_add_test(test_scene SOURCES scene/test_scene_io.cpp LIBS ink_scene)
ink_add_test(test_program SOURCES program/test_sha256.cpp program/test_plan.cpp
  LIBS ink_program nlohmann_json::nlohmann_json)
