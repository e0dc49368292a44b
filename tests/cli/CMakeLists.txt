add_executable(cli_tests
  binary.cpp
  golden_trace_test.cpp
  bounds_test.cpp
  scenario_mutation_test.cpp
  check_command_test.cpp
  replay_command_test.cpp
  sweep_command_test.cpp
  simulate_command_test.cpp
  paired_stats_test.cpp
  approximate_command_test.cpp
  output_file_test.cpp
  reduction_choice_test.cpp
  explore_test.cpp
)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cli_tests PRIVATE sortcheck_cli sortcheck_explore cpp-httplib::cpp-httplib
  GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  SORTCHECK_EXAMPLES_DIR="${SORTCHECK_EXAMPLES_DIR}"
  SORTCHECK_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SORTCHECK_TEST_DATA_DIR="${SORTCHECK_TEST_DATA_DIR}"
  SORTCHECK_BINARY="$<TARGET_FILE:sortcheck>")
add_dependencies(cli_tests sortcheck)
if(TARGET sortcheck-mpi)  # ReductionChoice compares its summary too.
  target_compile_definitions(cli_tests PRIVATE SORTCHECK_MPI_BINARY="$<TARGET_FILE:sortcheck-mpi>")
  add_dependencies(cli_tests sortcheck-mpi)
endif()
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)

# The JSON traces against their schema, with Debian's python3 and python3-jsonschema
# (scripts/install-deps.sh): docs/schemas/trace.schema.json.
find_program(SORTCHECK_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
# sortcheck_script_test(NAME SCRIPT [PROPERTY VALUE...]): the test `python3 SCRIPT SORTCHECK
# SOURCE_DIR`, labelled cli, with the further test properties given.
function(sortcheck_script_test name script)
  add_test(NAME ${name}
    COMMAND ${SORTCHECK_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
            $<TARGET_FILE:sortcheck> ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS cli ${ARGN})
endfunction()
sortcheck_script_test(TraceSchema.EveryKindOfTraceValidatesAndReplays trace_schema_test.py)
# The --json summaries of check, sweep and simulate against theirs:
# docs/schemas/{check,sweep,simulate}-summary.schema.json.
sortcheck_script_test(SummarySchema.EveryKindOfSummaryValidates summary_schema_test.py)

# The HTML viewer in a real browser: headless Chromium (scripts/install-deps.sh).
sortcheck_script_test(HtmlView.RendersEveryStepInChromiumWithoutScriptErrors html_view_test.py
  TIMEOUT 600 COST 10)

# `--graph` output renders with Graphviz (scripts/install-deps.sh installs it): the whole
# space of a small case, and a counterexample with its neighbours for a large one.
find_program(SORTCHECK_DOT dot REQUIRED)
add_test(NAME GraphFile.RendersWithGraphviz
  COMMAND sh -c "for sem in sync async; do \"$0\" check \"$1/examples/paper-section4.toml\" --semantics $sem --graph \"$2/$sem.dot\" --quiet >/dev/null; [ $? -eq 1 ] || exit 1; \"$3\" -Tsvg \"$2/$sem.dot\" -o \"$2/$sem.svg\" || exit 1; grep -q '<svg' \"$2/$sem.svg\" || exit 1; done; echo '1 passed, 0 failed'"
          $<TARGET_FILE:sortcheck> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${SORTCHECK_DOT})
set_tests_properties(GraphFile.RendersWithGraphviz PROPERTIES LABELS cli)
sortcheck_test_costs(
  Checkpoint.ACheckStoppedByItsTimeLimitAndResumedEndsAsAnUninterruptedOne 20
  SweepCommand.TheFourByTwoFamilyGivesThePinnedMatrix 20
  CheckCommand.TheTerminationEdgeListKeepsToTheMemoryLimit 10)

# docs/api.md's strategy-set skeleton is the file the user project compiles.
add_test(NAME Api.TheSkeletonInTheDocsIsTheOneThatCompiles
  COMMAND ${SORTCHECK_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/api_doc_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Api.TheSkeletonInTheDocsIsTheOneThatCompiles PROPERTIES LABELS cli)

# The man pages and the bash completion the build writes from the parsers (cli/manual.hpp):
# each page renders without a groff warning and shows check's options; the completion
# completes `sortcheck check --str` to --strategy, and more.
set(man_pages ${CMAKE_BINARY_DIR}/sortcheck.1)
if(TARGET sortcheck-mpi)
  list(APPEND man_pages ${CMAKE_BINARY_DIR}/sortcheck-mpi.1)
endif()
add_test(NAME Man.EveryPageRendersWithCheckOptions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_test.sh ${man_pages})
set_tests_properties(Man.EveryPageRendersWithCheckOptions PROPERTIES LABELS cli)
add_test(NAME Completion.CompletesCommandsOptionsAndValues
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh
          ${CMAKE_BINARY_DIR}/sortcheck.bash-completion)
set_tests_properties(Completion.CompletesCommandsOptionsAndValues PROPERTIES LABELS cli)

# The README's usage block lists every option the parsers define.
sortcheck_script_test(Usage.TheReadmeListsEveryOptionOfEveryCommand usage_test.py)

# docs/figures/figure1.dot is what `sortcheck figure1` draws from the model today.
add_test(NAME Figure1.TheCommittedDiagramIsTheModels
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/figure1.sh $<TARGET_FILE:sortcheck> --check)
set_tests_properties(Figure1.TheCommittedDiagramIsTheModels PROPERTIES LABELS cli)

# The documented figures against the commands beside them (`# expect:` lines in README.md
# and docs/*.md, and the tables scripts/findings.sh regenerates).
sortcheck_script_test(Findings.DocumentedFiguresMatchTheirCommands findings_test.py
  TIMEOUT 900 COST 30)
# The regenerated tables are about the documents, not memory safety: under the sanitizers,
# many times slower, only the `# expect:` lines are checked.
if(SORTCHECK_SANITIZE)
  set_tests_properties(Findings.DocumentedFiguresMatchTheirCommands PROPERTIES
    ENVIRONMENT FINDINGS_TABLES=0)
endif()

# `sortcheck explore` in headless Chromium, driven by puppeteer-core from npm (installed on
# first use into build/npm, or $SORTCHECK_NPM_DIR): clicks to the §4 deadlock, checks the
# state shown against check's trace, and saves screenshots. Labelled `npm`: `ctest -LE npm`
# skips it where the npm registry is out of reach; CI runs it.
find_program(SORTCHECK_NODE node REQUIRED)  # nodejs and npm: scripts/install-deps.sh
add_test(NAME ExploreBrowser.ClicksToTheSection4DeadlockInChromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/explore_browser_test.sh
          $<TARGET_FILE:sortcheck> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(ExploreBrowser.ClicksToTheSection4DeadlockInChromium PROPERTIES
  LABELS "cli;npm" TIMEOUT 600 COST 10)
