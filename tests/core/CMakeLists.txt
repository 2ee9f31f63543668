ink_add_test(test_scene_io SOURCES scene/test_scene_io.cpp LIBS ink_scene)
ink_add_test(test_terrain SOURCES terrain/test_terrain.cpp LIBS ink_terrain)
ink_add_test(test_planning SOURCES planning/test_planning.cpp LIBS ink_planning ink_scene)
ink_add_test(test_diagnosis SOURCES planning/test_diagnosis.cpp LIBS ink_planning ink_scene)
ink_add_test(test_planner_quality SOURCES planning/test_planner_quality.cpp LIBS ink_planning ink_scene)
ink_add_test(test_exact_clearance SOURCES planning/test_exact_clearance.cpp LIBS ink_planning ink_scene)
ink_add_test(test_definitions SOURCES planning/test_definitions.cpp LIBS ink_planning ink_scene)
ink_add_test(test_episode_generators SOURCES planning/test_episode_and_generators.cpp LIBS ink_planning ink_scene)
ink_add_test(test_large_scenes SOURCES planning/test_large_scenes.cpp LIBS ink_planning ink_scene
  TIMEOUT 120)
ink_add_test(test_program SOURCES program/test_sha256.cpp program/test_plan.cpp
  program/test_plan_limits.cpp
  LIBS ink_program nlohmann_json::nlohmann_json TIMEOUT 120)
ink_add_test(test_plan_builder SOURCES program/test_plan_builder.cpp LIBS ink_program ink_planning)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(learning)
