# The composition root: traces, pictures, commands, the C++ API; and the sortcheck binary.
sortcheck_library(cli
  files.cpp
  trace.cpp
  execute.cpp
  commands.cpp
  replay.cpp
  sweep.cpp
  simulate.cpp
  paired_stats.cpp
  graph_file.cpp
  msc.cpp
  html_view.cpp
  world_view.cpp
  api.cpp
  check_command.cpp
  suggest.cpp
  diagram.cpp
  manual.cpp
)
# GCC 12 at -O3 raises false maybe-uninitialized and stringop-overread warnings inside
# Boost.Graph's write_graphviz and libstdc++'s inlined comparisons here; only this file
# (clang has neither warning, and rejects the unknown options).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(graph_file.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-stringop-overread")
endif()
# Fig. 1 (docs/figures/figure1.svg, which Figure1.TheCommittedDiagramIsTheModels keeps equal
# to the model's transitions) inside the viewers (cli/world_view.hpp).
set(figure1 ${PROJECT_SOURCE_DIR}/docs/figures/figure1.svg)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${figure1})
file(READ ${figure1} SORTCHECK_FIGURE1_SVG)
configure_file(figure1_svg.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/figure1_svg.hpp @ONLY)
target_include_directories(sortcheck_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sortcheck_cli PUBLIC
  sortcheck_config sortcheck_properties sortcheck_model sortcheck_checker
  fmt::fmt nlohmann_json::nlohmann_json Boost::headers CLI11::CLI11)
# A checkpoint's fingerprint names the build that wrote it.
target_compile_definitions(sortcheck_cli PRIVATE SORTCHECK_VERSION="${PROJECT_VERSION}")

# `sortcheck explore` (cli/explore.hpp): a library of its own, outside the installed package,
# so that only the binary and its tests link the HTTP server.
add_library(sortcheck_explore STATIC explore.cpp explore_page.cpp)
target_link_libraries(sortcheck_explore PUBLIC sortcheck_cli PRIVATE cpp-httplib::cpp-httplib)

add_executable(sortcheck main.cpp)
target_link_libraries(sortcheck PRIVATE sortcheck_cli sortcheck_explore CLI11::CLI11)
target_compile_definitions(sortcheck PRIVATE SORTCHECK_VERSION="${PROJECT_VERSION}")
set_target_properties(sortcheck PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# sortcheck-mpi: check's command line, the distributed search (docs/distributed.md).
if(MPI_CXX_FOUND)
  add_executable(sortcheck-mpi mpi_main.cpp)
  target_link_libraries(sortcheck-mpi PRIVATE sortcheck_cli sortcheck_checker_mpi CLI11::CLI11)
  set_target_properties(sortcheck-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# The man pages and the bash completion, written by the binary from its own parsers
# (cli/manual.hpp), so that they cannot drift from --help; installed beside it.
set(SORTCHECK_MANUAL ${CMAKE_BINARY_DIR}/sortcheck.1)
set(SORTCHECK_COMPLETION ${CMAKE_BINARY_DIR}/sortcheck.bash-completion)
set(manual_outputs ${SORTCHECK_MANUAL} ${SORTCHECK_COMPLETION})
set(manual_commands
  COMMAND sortcheck help-export man > ${SORTCHECK_MANUAL}
  COMMAND sortcheck help-export bash-completion > ${SORTCHECK_COMPLETION})
if(TARGET sortcheck-mpi)
  list(APPEND manual_outputs ${CMAKE_BINARY_DIR}/sortcheck-mpi.1)
  list(APPEND manual_commands
    COMMAND sortcheck help-export mpi-man > ${CMAKE_BINARY_DIR}/sortcheck-mpi.1)
endif()
# Installed compressed, as Debian's policy asks (`man` reads either).
foreach(page ${manual_outputs})
  if(page MATCHES "\\.1$")
    list(APPEND manual_outputs_gz ${page}.gz)
    list(APPEND manual_commands COMMAND gzip -9nkf ${page})
  endif()
endforeach()
list(APPEND manual_outputs ${manual_outputs_gz})
add_custom_command(OUTPUT ${manual_outputs} ${manual_commands} DEPENDS sortcheck
  COMMENT "Writing the man pages and the bash completion from the parsers")
add_custom_target(sortcheck_manual ALL DEPENDS ${manual_outputs})
