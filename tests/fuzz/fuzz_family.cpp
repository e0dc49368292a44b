/// libFuzzer target: the family loaders, config::load_family on the input written to a file
/// (and family_size on what it loads) and config::parse_random_family on the input as text.
/// A ScenarioError or ConfigError is a rejection; any other exception escapes and crashes.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/family.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "tests/fuzz/input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace sortcheck::config;
  try {
    const Family f = load_family(sortcheck::fuzz::input_file(data, size, ".toml"));
    (void)family_size(f);
  } catch (const ScenarioError&) {
  } catch (const ConfigError&) {
  }
  try {
    (void)parse_random_family(text, "fuzz.toml");
  } catch (const ScenarioError&) {
  } catch (const ConfigError&) {
  }
  return 0;
}
