# Run configuration: scenario, family and random-family files (TOML), and the validated
# settings of one run (RunConfig) that every command, the API, the tests and the benchmarks
# build their models from.
sortcheck_library(config
  toml_shape.cpp
  scenario_file.cpp
  family.cpp
  run_config.cpp
)
target_link_libraries(sortcheck_config PUBLIC
  sortcheck_properties sortcheck_model sortcheck_checker fmt::fmt tomlplusplus::tomlplusplus)
