ink_add_test(test_scene SOURCES scene/test_scene_io.cpp LIBS ink_scene)
add_subdirectory(perception)
add_subdirectory(sim)
