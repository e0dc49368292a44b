# The protocol: agents, messages, channels, the world, strategy sets. Knows nothing of
# search; links the checker for its concept header only.
sortcheck_library(model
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
  strategies/detection.cpp
)
target_link_libraries(sortcheck_model PUBLIC sortcheck_checker fmt::fmt)
