#pragma once
/// Scenario families (docs/cli-extensions.md "Families"): one area and agent layout, and
/// every placement of a range of objects in it, checked by `sortcheck sweep`.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "model/scenario.hpp"

namespace sortcheck::config {

/// Bounds of [family] sample, seed (TOML's integers) and time_limit, shared by `sweep`'s options.
inline constexpr std::uint64_t max_sample = 1'000'000'000;
inline constexpr std::uint64_t max_seed = std::numeric_limits<std::int64_t>::max();
inline constexpr double max_time_limit = 1e9;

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
  double time_limit = 0;  ///< Seconds per check, 0 = none; reaching it: incomplete, as max_states.
  std::uint64_t sample = 0;  ///< Check this many scenarios drawn at random; 0 = all of them.
  std::uint64_t seed = 1;    ///< The draw's seed (sample_of).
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

/// How many distinct scenarios the family has (a count listed twice in `objects` counts
/// once): the sum over counts k of C(F, k) * R^k, F free cells and R values of n_i. None
/// when that is more than 2^64 - 1.
[[nodiscard]] std::optional<std::uint64_t> family_size(const Family& f);

/// `k` distinct scenarios of the family drawn at random from `seed`, smallest first as
/// scenarios_of orders them, without enumerating the family: each draw picks a count of
/// objects in proportion to the scenarios it has, then that many distinct free cells and
/// each n_i uniformly; a draw equal (as a set of placements) to an earlier one is redrawn.
/// The same seed gives the same scenarios with every standard library: checker::Random
/// (std::mt19937_64 and its own unbiased mapping). Requires k below family_size(f).
[[nodiscard]] std::vector<model::Scenario> sample_of(const Family& f, std::uint64_t k,
                                                     std::uint64_t seed);

}  // namespace sortcheck::config
