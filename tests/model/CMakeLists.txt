add_executable(model_tests
  placeholder_test.cpp
)
target_link_libraries(model_tests PRIVATE sortcheck_cli GTest::gtest_main)
target_compile_definitions(model_tests PRIVATE SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}")
gtest_discover_tests(model_tests PROPERTIES LABELS model)
