add_executable(properties_tests
  placeholder_test.cpp
)
target_link_libraries(properties_tests PRIVATE sortcheck_cli GTest::gtest_main)
target_compile_definitions(properties_tests PRIVATE SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}")
gtest_discover_tests(properties_tests PROPERTIES LABELS properties)
