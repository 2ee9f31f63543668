add_test(NAME inkctl_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inkctl_cli_test.sh $<TARGET_FILE:inkctl> ${PROJECT_SOURCE_DIR})
add_test(NAME inkctl_sim
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inkctl_sim_test.sh $<TARGET_FILE:inkctl> ${PROJECT_SOURCE_DIR})
add_test(NAME inkctl_program
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inkctl_program_test.sh $<TARGET_FILE:inkctl> ${PROJECT_SOURCE_DIR})
add_test(NAME inkctl_learn
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inkctl_learn_test.sh $<TARGET_FILE:inkctl> ${PROJECT_SOURCE_DIR})
add_test(NAME install_and_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_package PROPERTIES TIMEOUT 900 RESOURCE_LOCK xvfb)
