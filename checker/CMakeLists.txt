# The generic explorer: links none of sortcheck's other libraries.
add_library(sortcheck_checker STATIC
  state_store.cpp
  process_memory.cpp
  termination.cpp
)
target_include_directories(sortcheck_checker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sortcheck_checker PRIVATE Boost::headers)
