# The protocol: agents, messages, channels, the world, strategy sets. Knows nothing of
# search; links the checker for its concept header only.
add_library(sortcheck_model STATIC
  scenario.cpp
  generator.cpp
  readings.cpp
  engine.cpp
  engine_schemes.cpp
  object_sorting_model.cpp
  reduction.cpp
  state_codec.cpp
  format.cpp
  strategies/strategy_set.cpp
  strategies/feasible_sequence.cpp
  strategies/feasible.cpp
)
target_include_directories(sortcheck_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sortcheck> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(sortcheck_model PROPERTIES EXPORT_NAME model)
target_link_libraries(sortcheck_model PUBLIC sortcheck_checker fmt::fmt)
