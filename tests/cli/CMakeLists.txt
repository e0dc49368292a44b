add_executable(cli_tests
  binary.cpp
  scenario_file_test.cpp
  scenario_mutation_test.cpp
  check_command_test.cpp
  replay_command_test.cpp
  sweep_command_test.cpp
  simulate_command_test.cpp
)
target_link_libraries(cli_tests PRIVATE sortcheck_cli GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}"
  SORTCHECK_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SORTCHECK_BINARY="$<TARGET_FILE:sortcheck>")
add_dependencies(cli_tests sortcheck)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)
