# sortcheck-mpi under mpirun on this machine (docs/distributed.md): registered only where
# MPI is found. Needs jq (scripts/install-deps.sh); as root, Open MPI's allow-run-as-root
# variables in the environment (.ci/run exports them), else the tests are skipped.
find_program(SORTCHECK_MPIRUN mpirun REQUIRED)
find_program(SORTCHECK_JQ jq REQUIRED)
foreach(part sync async replay bounds refused)
  add_test(NAME mpi.${part}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:sortcheck>
            $<TARGET_FILE:sortcheck-mpi> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${part}
            ${part} $<BOOL:${SORTCHECK_SANITIZE}>)
  # Each runs up to four ranks on this machine's cores: one at a time.
  set_tests_properties(mpi.${part} PROPERTIES LABELS mpi SKIP_RETURN_CODE 77 TIMEOUT 300
    RUN_SERIAL TRUE)
  # Open MPI leaks at MPI_Finalize, in plugins it has unloaded by then (LeakSanitizer sees
  # "<unknown module>", which no suppression can name): the leak check is off for the
  # ranks, the address and undefined-behaviour checks stay on. The search itself runs
  # under LeakSanitizer in checker_tests, over threads.
  if(SORTCHECK_SANITIZE)
    set_tests_properties(mpi.${part} PROPERTIES
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endforeach()
