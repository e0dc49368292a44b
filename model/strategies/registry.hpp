#pragma once
/// THE registry of strategy sets. Adding a set is one new header plus one entry in
/// `AllStrategySets`; the CLI and the typed tests pick it up from here.

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "model/strategies/base.hpp"
#include "model/strategies/detection.hpp"
#include "model/strategies/feasible.hpp"
#include "model/strategies/priority.hpp"

namespace sortcheck::model {

template <StrategySet... S>
struct StrategyList {
  static constexpr std::array<StrategyTable, sizeof...(S)> tables{table_of<S>()...};
};

using AllStrategySets = StrategyList<Base, Detection, Priority, Feasible>;

/// The strategy set called `name`, if any.
[[nodiscard]] inline std::optional<StrategyTable> find_strategy(std::string_view name) {
  for (const auto& t : AllStrategySets::tables)
    if (t.name == name) return t;
  return std::nullopt;
}

/// "base|detection|..." for messages.
[[nodiscard]] inline std::string strategy_names(std::string_view sep = "|") {
  std::string out;
  for (const auto& t : AllStrategySets::tables) {
    if (!out.empty()) out += sep;
    out += t.name;
  }
  return out;
}

}  // namespace sortcheck::model
