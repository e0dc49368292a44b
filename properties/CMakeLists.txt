# What must hold, each property named and cited to the paper.
add_library(sortcheck_properties STATIC
  invariants.cpp
  deadlock.cpp
  timed.cpp
  catalogue.cpp
)
target_include_directories(sortcheck_properties PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sortcheck_properties PUBLIC sortcheck_model sortcheck_checker)
