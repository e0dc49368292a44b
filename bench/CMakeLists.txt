# Benchmarks (Google Benchmark) that print states/s and bytes per stored state.
add_executable(sortcheck_bench
  explore_bench.cpp
  simulate_bench.cpp
)
target_link_libraries(sortcheck_bench PRIVATE sortcheck_config benchmark::benchmark)
target_compile_definitions(sortcheck_bench PRIVATE SORTCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sortcheck_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
