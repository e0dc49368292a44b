# One GoogleTest executable per folder under test, registered with CTest.
include(GoogleTest)

# Where the examples live, for tests that load them.
set(SORTCHECK_EXAMPLES_DIR ${PROJECT_SOURCE_DIR}/examples)
# Inputs several test folders share.
set(SORTCHECK_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data)

# sortcheck_test_costs(NAME SECONDS [NAME SECONDS ...]): the folder's longest tests and
# about how long each runs, so that `ctest -j` starts them first even without the cost data
# of an earlier run (a clean clone, CI): a long test started last leaves the other core idle
# at the end. Called after gtest_discover_tests, whose test list CTest reads first; a name
# that is no test (renamed) changes nothing. Seconds: the sanitizers' build, for the order only.
function(sortcheck_test_costs)
  set(content "")
  while(ARGN)
    list(POP_FRONT ARGN name seconds)
    string(APPEND content "set_tests_properties([=[${name}]=] PROPERTIES COST ${seconds})\n")
  endwhile()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_costs.cmake "${content}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
    ${CMAKE_CURRENT_BINARY_DIR}/test_costs.cmake)
endfunction()

add_subdirectory(checker)
add_subdirectory(model)
add_subdirectory(properties)
add_subdirectory(config)
add_subdirectory(cli)
add_subdirectory(sanity)
add_subdirectory(differential)
# sortcheck-mpi under mpirun, where MPI was found (docs/distributed.md).
if(TARGET sortcheck-mpi)
  add_subdirectory(mpi)
endif()
