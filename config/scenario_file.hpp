#pragma once
/// Loading scenario files (cli.md "Scenario files"). Every rejection names the file, the
/// line and what is wrong.

#include <string>
#include <vector>

#include "config/scenario_error.hpp"
#include "model/generator.hpp"
#include "model/scenario.hpp"

namespace sortcheck::config {

/// What the loader accepts (docs/scenario-format.md "Limits"): bounds that keep every derived
/// table small and every counter of a state within its width (the paper's scale is
/// 100 x 100 cells, 50 agents, 200 objects). config/toml_shape.hpp bounds the file itself.
inline constexpr long max_cells = 1'000'000;
inline constexpr long max_agents = 1000;
inline constexpr long max_objects = 10'000;

/// Parses and validates the TOML scenario at `path`. Throws ScenarioError.
[[nodiscard]] model::Scenario load_scenario(const std::string& path);

/// Parses and validates TOML text; `origin` names it in messages. Throws ScenarioError.
/// With `family`, the text is a family file: it may have a [family] table and no objects.
[[nodiscard]] model::Scenario parse_scenario(std::string_view text, const std::string& origin,
                                             bool family = false);

/// A random family (docs/cli-extensions.md "Random families"): a [generate] table whose
/// `agents` and `objects` may be lists; each (N, M) is a point, agents outer.
struct RandomFamily {
  std::string name;
  std::vector<model::GenerateSpec> points;
};

/// Which kind of file the text is: a random family has a [generate] table, a family that
/// `sweep` enumerates a [family] table; anything else (unparsable text too) is read as a
/// scenario, whose loader reports what is wrong.
enum class FileKind { Scenario, Family, RandomFamily };
[[nodiscard]] FileKind file_kind(std::string_view text);

/// Parses and validates a random family. Throws ScenarioError.
[[nodiscard]] RandomFamily parse_random_family(std::string_view text, const std::string& origin);

/// The scenario as a TOML file that load_scenario reads back to the same scenario.
[[nodiscard]] std::string scenario_toml(const model::Scenario& s, std::string_view description);

}  // namespace sortcheck::config
