# The layering: no checker/ file includes model/, properties/ or cli/.
add_test(NAME sanity.checker_includes_nothing_of_ours
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/checker -DFORBIDDEN=model/|properties/|cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME sanity.model_includes_no_properties_or_cli
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/model -DFORBIDDEN=properties/|cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME sanity.properties_includes_no_cli
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/properties -DFORBIDDEN=cli/
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(sanity.checker_includes_nothing_of_ours sanity.model_includes_no_properties_or_cli
  sanity.properties_includes_no_cli PROPERTIES LABELS sanity)
