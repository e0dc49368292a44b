# libFuzzer targets (docs/fuzzing.md), built with SORTCHECK_FUZZ=ON under clang; the
# libraries they link are instrumented from the top-level CMakeLists.txt.
function(sortcheck_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

sortcheck_fuzzer(fuzz_scenario sortcheck_config)
sortcheck_fuzzer(fuzz_family sortcheck_config)
sortcheck_fuzzer(fuzz_replay sortcheck_cli)
add_custom_target(fuzzers DEPENDS fuzz_scenario fuzz_family fuzz_replay)
