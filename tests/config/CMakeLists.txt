# Scenario files and run configurations, without the CLI.
add_executable(config_tests
  scenario_file_test.cpp
  run_config_test.cpp
  family_test.cpp
)
target_include_directories(config_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(config_tests PRIVATE sortcheck_config GTest::gtest_main)
target_compile_definitions(config_tests PRIVATE SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}"
  SORTCHECK_TEST_DATA_DIR="${SORTCHECK_TEST_DATA_DIR}")
gtest_discover_tests(config_tests PROPERTIES LABELS config)
