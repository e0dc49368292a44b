# The differential test (docs/reduction.md "Differential test"): small random scenarios,
# every strategy set under async, reduced vs unreduced, one thread vs two, BFS vs DFS; and,
# where sortcheck-mpi is built, one rank vs two. Label `differential`.
add_library(differential_scenarios STATIC small_scenarios.cpp checks.cpp)
target_include_directories(differential_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(differential_scenarios PUBLIC sortcheck_config)

add_executable(differential_tests differential_test.cpp)
target_link_libraries(differential_tests PRIVATE differential_scenarios GTest::gtest_main)
# Fewer scenarios and a smaller bound in the sanitizers' build (and any build with asserts).
target_compile_definitions(differential_tests PRIVATE
  SORTCHECK_DIFF_SANITIZED=$<BOOL:${SORTCHECK_SANITIZE}>
  SORTCHECK_DIFF_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/failures")
gtest_discover_tests(differential_tests PROPERTIES LABELS differential TIMEOUT 600)

# The audit of the coarse readings against the fine model (docs/findings.md, issue 22).
add_executable(reading_audit_tests reading_audit_test.cpp)
target_link_libraries(reading_audit_tests PRIVATE differential_scenarios GTest::gtest_main)
target_compile_definitions(reading_audit_tests PRIVATE
  SORTCHECK_DIFF_SANITIZED=$<BOOL:${SORTCHECK_SANITIZE}>
  SORTCHECK_AUDIT_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/reading_audit")
gtest_discover_tests(reading_audit_tests PROPERTIES LABELS differential TIMEOUT 600)

# The same scenarios as files, for sortcheck-mpi.
add_executable(differential_scenarios_writer write_scenarios.cpp)
set_target_properties(differential_scenarios_writer PROPERTIES OUTPUT_NAME differential_scenarios)
target_link_libraries(differential_scenarios_writer PRIVATE differential_scenarios)

# One rank vs two, where sortcheck-mpi is built (tests/mpi's conventions: jq, Open MPI's
# allow-run-as-root variables, the leak check off for the ranks under the sanitizers).
if(TARGET sortcheck-mpi)
  find_program(SORTCHECK_DIFF_MPIRUN mpirun REQUIRED)
  find_program(SORTCHECK_DIFF_JQ jq REQUIRED)
  add_test(NAME differential.mpi
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_differential.sh $<TARGET_FILE:sortcheck>
            $<TARGET_FILE:sortcheck-mpi> $<TARGET_FILE:differential_scenarios_writer>
            ${CMAKE_CURRENT_BINARY_DIR}/mpi $<BOOL:${SORTCHECK_SANITIZE}>)
  set_tests_properties(differential.mpi PROPERTIES LABELS "differential;mpi" SKIP_RETURN_CODE 77
    TIMEOUT 600 RUN_SERIAL TRUE)
  if(SORTCHECK_SANITIZE)
    set_tests_properties(differential.mpi PROPERTIES
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
# The longest tests of the suite in Release (some 40 s of a core each). CMake 3.25 names a
# parameterised test with its parameter's comment; the plain name is listed too.
set(costs "")
foreach(set base detection priority feasible)
  set(name AllStrategySets/Differential.SearchesAgreeOnSmallRandomScenarios/${set})
  list(APPEND costs ${name} 200 "${name}  # GetParam() = \"${set}\"" 200)
endforeach()
list(APPEND costs ReadingAudit.CoarseReadingsAgainstTheFineModel 100)
sortcheck_test_costs(${costs})
