/// libFuzzer target: cli::run_replay on the input written to a file, output to strings. It
/// reports every problem as an exit status 0..3 and must never throw: an exception escapes
/// and crashes, and another status aborts, as findings.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "cli/commands.hpp"
#include "tests/fuzz/input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::ostringstream out, err;
  const int status =
      sortcheck::cli::run_replay(sortcheck::fuzz::input_file(data, size, ".json"), out, err);
  if (status < 0 || status > 3) {
    std::fprintf(stderr, "run_replay returned %d, not 0..3\n", status);
    std::abort();
  }
  return 0;
}
