add_executable(model_tests
  figure1_test.cpp
  model_test.cpp
  feasible_sequence_test.cpp
  schemes_test.cpp
  simulation_test.cpp
)
target_include_directories(model_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(model_tests PRIVATE sortcheck_config GTest::gtest_main)
target_compile_definitions(model_tests PRIVATE SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}")
gtest_discover_tests(model_tests PROPERTIES LABELS model)
sortcheck_test_costs(
  LegalSuccessor.AgreesWithTheListedActionsOnEveryReachableState 27
  FeasibleSequence.AgreesWithBruteForceOverAllPermutations 13
  Detection.ATimeoutBeyondSixteenBitsIsReachedNotWrapped 10)
