# The generic explorer: links none of sortcheck's other libraries.
sortcheck_library(checker
  state_store.cpp
  tree_store.cpp
  concurrent_state_store.cpp
  process_memory.cpp
  bounds.cpp
  termination.cpp
  checkpoint.cpp
  output_file.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(sortcheck_checker PUBLIC Threads::Threads
  PRIVATE Boost::headers xxhash::xxhash)  # xxHash: the checkpoints' checksum
# The distributed search's transport over MPI, for sortcheck-mpi alone (the search itself,
# distributed_explorer.hpp, is a header over checker/transport.hpp and needs no MPI).
if(MPI_CXX_FOUND)
  add_library(sortcheck_checker_mpi STATIC mpi/mpi_transport.cpp)
  target_link_libraries(sortcheck_checker_mpi PUBLIC sortcheck_checker PRIVATE MPI::MPI_CXX)
endif()
