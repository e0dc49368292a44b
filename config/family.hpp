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

/// The scenarios of a family, smallest first: fewer objects, then the lower total of n_i,
/// then placements in cell order (a placement's cells ascending, compared as a sequence;
/// then its n_i, likewise). Objects are placed as sets of cells (never as permutations, so
/// relabelled duplicates do not arise), each with every n_i in range. Each scenario is
/// made from its index (unranking, by the combinatorial number system), so neither listing
/// nor walking the family is needed: memory grows with the area and the objects, never
/// with the family, and any index is reached at once (a sweep's workers take any).
class FamilyScenarios {
 public:
  explicit FamilyScenarios(const Family& f);
  /// family_size(f).
  [[nodiscard]] std::optional<std::uint64_t> size() const { return size_; }
  /// The scenario at `index` (0-based), named FAMILY-N as it was when the family was
  /// listed count by count in `objects` order, then placement by placement, then n_i by
  /// n_i (FAMILY-sorted-N, N = index + 1, past 2^64 - 1). Throws std::out_of_range past
  /// the last.
  [[nodiscard]] model::Scenario operator[](std::uint64_t index) const;

 private:
  Family f_;
  std::uint64_t free_ = 0, range_ = 0;  ///< F free cells, R values of n_i.
  std::vector<int> counts_;             ///< The counts of objects, ascending.
  /// FAMILY-N's N - 1 of each count's first scenario, as listed in `objects`.
  std::vector<std::optional<std::uint64_t>> listed_first_;
  /// ways_[m][t]: the m values of n_i - need_min (each below R) that sum to t.
  std::vector<std::vector<std::optional<std::uint64_t>>> ways_;
  std::optional<std::uint64_t> size_;
  [[nodiscard]] std::optional<std::uint64_t> ways(std::size_t m, std::uint64_t t) const;
};

/// Every scenario of the family in FamilyScenarios's order, as one vector: for small
/// families (throws std::length_error past 2^64 - 1 scenarios).
[[nodiscard]] std::vector<model::Scenario> scenarios_of(const Family& f);

/// How many scenarios the family has: the sum over counts k of C(F, k) * R^k, F free
/// cells and R values of n_i. None when that is more than 2^64 - 1.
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
