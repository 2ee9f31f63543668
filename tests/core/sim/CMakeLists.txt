ink_add_test(test_kinematics SOURCES test_kinematics.cpp LIBS ink_sim)
