# What must hold, each property named and cited to the paper.
sortcheck_library(properties
  invariants.cpp
  deadlock.cpp
  timed.cpp
  catalogue.cpp
)
target_link_libraries(sortcheck_properties PUBLIC sortcheck_model sortcheck_checker)
