ink_add_test(test_hw_engine SOURCES test_grbl_reply.cpp test_grbl_engine.cpp LIBS ink_hw)
