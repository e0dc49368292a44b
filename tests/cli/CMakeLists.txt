add_executable(cli_tests
  scenario_file_test.cpp
)
target_link_libraries(cli_tests PRIVATE sortcheck_cli GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}"
  SORTCHECK_BINARY="$<TARGET_FILE:sortcheck>")
add_dependencies(cli_tests sortcheck)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)
