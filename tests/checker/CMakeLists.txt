# The explorers on toy systems only: they must not need the protocol model.
add_executable(checker_tests
  explorer_test.cpp
  state_store_test.cpp
  parallel_explorer_test.cpp
  termination_test.cpp
  checkpoint_test.cpp
  approximate_test.cpp
  distributed_explorer_test.cpp
  race_test.cpp
)
target_include_directories(checker_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(checker_tests PRIVATE sortcheck_checker GTest::gtest_main)
gtest_discover_tests(checker_tests PROPERTIES LABELS checker)
sortcheck_test_costs(
  Explorer.AMemoryLimitRefusesTheIndexDoublingThatWouldPassIt 10
  Checkpoint.ACheckpointEditedWithItsChecksumMadeAgainNeverCrashesTheSearch 10)
