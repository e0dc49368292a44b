# The layering: checker < model < properties < config < cli; no folder includes one above it.
add_test(NAME sanity.checker_includes_nothing_of_ours
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/checker
          -DFORBIDDEN=model/|properties/|config/|cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME sanity.model_includes_no_properties_config_or_cli
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/model -DFORBIDDEN=properties/|config/|cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME sanity.properties_includes_no_config_or_cli
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/properties -DFORBIDDEN=config/|cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME sanity.config_includes_no_cli
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/config -DFORBIDDEN=cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
# Tests of the layers below cli/ and the benchmarks build without it.
add_test(NAME sanity.tests_and_bench_below_cli_include_no_cli
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/tests/model|${PROJECT_SOURCE_DIR}/tests/properties|${PROJECT_SOURCE_DIR}/tests/config|${PROJECT_SOURCE_DIR}/bench
          -DFORBIDDEN=cli/ -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(sanity.checker_includes_nothing_of_ours
  sanity.model_includes_no_properties_config_or_cli sanity.properties_includes_no_config_or_cli
  sanity.config_includes_no_cli sanity.tests_and_bench_below_cli_include_no_cli
  PROPERTIES LABELS sanity)
