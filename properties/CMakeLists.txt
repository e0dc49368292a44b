# What must hold, each property named and cited to the paper.
add_library(sortcheck_properties STATIC
  invariants.cpp
  deadlock.cpp
  timed.cpp
  catalogue.cpp
)
target_include_directories(sortcheck_properties PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sortcheck> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(sortcheck_properties PROPERTIES EXPORT_NAME properties)
target_link_libraries(sortcheck_properties PUBLIC sortcheck_model sortcheck_checker)
