# A project of your own that tests a changed strategy set against sortcheck, installed as a
# CMake package (docs/api.md). From the sortcheck checkout:
#   cmake --install build --prefix /tmp/sortcheck
#   cmake -S examples/user-project -B /tmp/user -DCMAKE_PREFIX_PATH=/tmp/sortcheck
#   cmake --build /tmp/user && ctest --test-dir /tmp/user --output-on-failure
cmake_minimum_required(VERSION 3.25)
project(sortcheck_user_project LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sortcheck 0.1 CONFIG REQUIRED)
find_package(GTest REQUIRED)
enable_testing()

# The scenarios this project checks: the paper's §4 example and a crowded one.
set(scenarios ${CMAKE_CURRENT_SOURCE_DIR}/scenarios)

add_executable(my_strategy_test my_strategy_test.cpp)
target_link_libraries(my_strategy_test PRIVATE sortcheck::cli GTest::gtest_main)
target_compile_definitions(my_strategy_test PRIVATE SCENARIOS="${scenarios}")
add_test(NAME my_strategy_test COMMAND my_strategy_test)

# A set broken on purpose: its test must fail, and print the counterexample.
add_executable(broken_strategy_test broken_strategy_test.cpp)
target_link_libraries(broken_strategy_test PRIVATE sortcheck::cli GTest::gtest_main)
target_compile_definitions(broken_strategy_test PRIVATE SCENARIOS="${scenarios}")
add_test(NAME broken_strategy_fails_with_its_trace COMMAND broken_strategy_test)
set_tests_properties(broken_strategy_fails_with_its_trace PROPERTIES
  PASS_REGULAR_EXPRESSION "counterexample to safety_groups_within_need.*FAILED"
  FAIL_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test")

# The skeleton of a strategy set from scratch that docs/api.md shows, compiled and run.
add_executable(skeleton_test skeleton_test.cpp)
target_link_libraries(skeleton_test PRIVATE sortcheck::cli GTest::gtest_main)
target_compile_definitions(skeleton_test PRIVATE SCENARIOS="${scenarios}")
add_test(NAME skeleton_test COMMAND skeleton_test)
