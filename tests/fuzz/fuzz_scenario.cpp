/// libFuzzer target: config::parse_scenario on the input as TOML text, as a scenario and as
/// a family's layout. A ScenarioError or ConfigError is a rejection; any other exception
/// escapes and crashes, as a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/run_config.hpp"
#include "config/scenario_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace sortcheck::config;
  for (const bool family : {false, true}) {
    try {
      (void)parse_scenario(text, "fuzz.toml", family);
    } catch (const ScenarioError&) {
    } catch (const ConfigError&) {
    }
  }
  (void)file_kind(text);
  return 0;
}
