# Learning tests run torch on 2 threads; OpenMP's passive wait (threads sleep instead of
# spinning) keeps them fast on a busy machine. Same as ink_add_test plus that environment.
function(ink_add_learning_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ink_learning GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE INK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()
ink_add_learning_test(test_learning_networks test_networks.cpp)
ink_add_learning_test(test_learning test_learning.cpp)
ink_add_learning_test(test_heatmap_picture test_heatmap_picture.cpp)
ink_add_learning_test(test_labels test_labels.cpp)
