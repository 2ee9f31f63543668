ink_add_test(test_kinematics SOURCES test_kinematics.cpp LIBS ink_sim)
ink_add_test(test_pick_place SOURCES test_pick_place.cpp LIBS ink_sim)
ink_add_test(test_environment SOURCES test_environment.cpp LIBS ink_sim ink_planning)
ink_add_test(test_observation SOURCES test_observation.cpp LIBS ink_sim ink_planning)
