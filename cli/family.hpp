#pragma once
/// Scenario families (docs/cli-extensions.md "Families"): one area and agent layout, and
/// every placement of a range of objects in it, checked by `sortcheck sweep`.

#include <cstdint>
#include <string>
#include <vector>

#include "model/scenario.hpp"

namespace sortcheck::cli {

struct Family {
  std::string name;
  model::Scenario layout;          ///< Area and agents; no objects.
  std::vector<int> object_counts;  ///< How many objects, e.g. {2, 3}.
  int need_min = 1, need_max = 1;  ///< The range of n_i, inclusive.
  model::Cell to{};                ///< Every object's destination; no object starts there.
  std::vector<std::string> strategies;
  std::vector<std::string> properties;  ///< Property groups, each checked on its own.
  std::string semantics = "sync";
  int latency = 1;
  std::uint64_t max_states = 100'000;  ///< Per check; reaching it makes the cell incomplete.
  /// The readings axis (`variants = [...]`): each a label ("defaults" or space-separated
  /// KEY=VALUE) and the reading it gives over the layout's [variants]. One, the layout's
  /// own, when the family lists none.
  struct Reading {
    std::string label;
    model::Readings readings;
  };
  std::vector<Reading> readings;
};

/// Loads a family file. Throws ScenarioError ("FILE:LINE: message").
[[nodiscard]] Family load_family(const std::string& path);

/// Every scenario of the family, smallest first: fewer objects, then the lower total of
/// n_i, then placements in cell order. Objects are placed as sets of cells (never as
/// permutations, so relabelled duplicates do not arise), each with every n_i in range.
[[nodiscard]] std::vector<model::Scenario> scenarios_of(const Family& f);

}  // namespace sortcheck::cli
