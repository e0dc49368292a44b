add_executable(properties_tests
  pinned_counts_test.cpp
  properties_test.cpp
  findings_test.cpp
  reduction_audit_test.cpp
  parallel_test.cpp
  readings_test.cpp
  approximate_audit_test.cpp
)
target_include_directories(properties_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(properties_tests PRIVATE sortcheck_config GTest::gtest_main)
target_compile_definitions(properties_tests PRIVATE SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}"
  SORTCHECK_TESTS_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(properties_tests PROPERTIES LABELS properties)
