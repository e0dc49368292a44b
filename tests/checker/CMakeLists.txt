add_executable(checker_tests
  placeholder_test.cpp
)
target_link_libraries(checker_tests PRIVATE sortcheck_cli GTest::gtest_main)
target_compile_definitions(checker_tests PRIVATE SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}")
gtest_discover_tests(checker_tests PROPERTIES LABELS checker)
