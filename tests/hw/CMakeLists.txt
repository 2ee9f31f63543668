ink_add_test(test_hw_engine SOURCES test_grbl_reply.cpp test_grbl_engine.cpp LIBS ink_hw)
ink_add_test(test_hw_streaming SOURCES test_streaming.cpp qt_environment.cpp LIBS ink_hw)
ink_add_test(test_hw_faults SOURCES test_faults.cpp qt_environment.cpp LIBS ink_hw)
