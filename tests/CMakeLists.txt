# One GoogleTest executable per folder under test, registered with CTest.
include(GoogleTest)

# Where the examples live, for tests that load them.
set(SORTCHECK_EXAMPLES_DIR ${PROJECT_SOURCE_DIR}/examples)
# Inputs several test folders share.
set(SORTCHECK_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data)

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
