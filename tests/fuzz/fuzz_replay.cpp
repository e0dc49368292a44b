/// libFuzzer target: cli::run_replay on the input written to a file, output to strings. It
/// reports every problem as an exit status 0..3 and must never throw: an exception escapes
/// and crashes, and another status aborts, as findings. Skips a trace whose scenario's TOML
/// hits a known toml++ bug (known_toml_bugs.hpp).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "tests/fuzz/input_file.hpp"
#include "tests/fuzz/known_toml_bugs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto root = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (root.is_object() && root.contains("scenario") && root["scenario"].is_object() &&
      root["scenario"].contains("toml") && root["scenario"]["toml"].is_string() &&
      sortcheck::fuzz::hits_known_toml_bug(root["scenario"]["toml"].get<std::string>()))
    return -1;  // Not kept in the corpus.
  std::ostringstream out, err;
  const int status =
      sortcheck::cli::run_replay(sortcheck::fuzz::input_file(data, size, ".json"), out, err);
  if (status < 0 || status > 3) {
    std::fprintf(stderr, "run_replay returned %d, not 0..3\n", status);
    std::abort();
  }
  return 0;
}
