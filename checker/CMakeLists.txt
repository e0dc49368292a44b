# The generic explorer: links none of sortcheck's other libraries.
sortcheck_library(checker
  state_store.cpp
  tree_store.cpp
  concurrent_state_store.cpp
  process_memory.cpp
  bounds.cpp
  termination.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(sortcheck_checker PUBLIC Threads::Threads PRIVATE Boost::headers)
