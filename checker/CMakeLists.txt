# The generic explorer: links none of sortcheck's other libraries.
add_library(sortcheck_checker STATIC
  state_store.cpp
  tree_store.cpp
  concurrent_state_store.cpp
  process_memory.cpp
  termination.cpp
)
target_include_directories(sortcheck_checker PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sortcheck> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(sortcheck_checker PROPERTIES EXPORT_NAME checker)
find_package(Threads REQUIRED)
target_link_libraries(sortcheck_checker PUBLIC Threads::Threads PRIVATE Boost::headers)
