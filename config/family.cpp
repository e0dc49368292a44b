#include "config/family.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "checker/random.hpp"
#include "config/scenario_file.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::config {

namespace {

[[noreturn]] void fail(const std::string& file, const toml::node& at, const std::string& what) {
  throw ScenarioError(file, static_cast<long>(at.source().begin.line), what);
}

[[nodiscard]] long integer(const std::string& file, const toml::node& n, std::string_view what,
                           long lo, long hi) {
  const auto v = n.value_exact<int64_t>();
  if (!v) fail(file, n, fmt::format("{} must be an integer", what));
  if (*v < lo || *v > hi) fail(file, n, fmt::format("{} must be between {} and {}", what, lo, hi));
  return static_cast<long>(*v);
}

[[nodiscard]] std::vector<std::string> strings(const std::string& file, const toml::node& n,
                                               std::string_view what) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->empty()) fail(file, n, fmt::format("{} must be a non-empty array", what));
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    const auto v = e.value_exact<std::string>();
    if (!v) fail(file, e, fmt::format("{} must hold strings", what));
    out.push_back(*v);
  }
  return out;
}

/// The cells but the destination, in the order scenarios are listed (row by row): how
/// many, and the i-th.
[[nodiscard]] std::uint64_t free_count(const Family& f) {
  return static_cast<std::uint64_t>(f.layout.width) * static_cast<std::uint64_t>(f.layout.height) -
         1;
}
[[nodiscard]] model::Cell free_cell(const Family& f, std::size_t i) {
  const auto to = static_cast<std::size_t>(f.to.y) * static_cast<std::size_t>(f.layout.width) +
                  static_cast<std::size_t>(f.to.x);
  const std::size_t at = i < to ? i : i + 1;
  const auto width = static_cast<std::size_t>(f.layout.width);
  return {static_cast<int>(at % width), static_cast<int>(at / width)};
}

/// The family's scenario with objects on the free cells at[i], each needing need[i] agents.
[[nodiscard]] model::Scenario scenario(const Family& f, const std::vector<std::size_t>& at,
                                       const std::vector<int>& need, std::string name) {
  model::Scenario s = f.layout;
  for (std::size_t i = 0; i < at.size(); ++i)
    s.objects.push_back({free_cell(f, at[i]), f.to, need[i]});
  s.name = std::move(name);
  return s;
}

[[nodiscard]] std::vector<int> distinct_counts(const Family& f) {
  std::vector<int> counts = f.object_counts;
  std::sort(counts.begin(), counts.end());
  counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  return counts;
}

/// Counting saturates: none stands for "more than 2^64 - 1".
constexpr std::uint64_t no_more = std::numeric_limits<std::uint64_t>::max();

[[nodiscard]] std::optional<std::uint64_t> times(std::optional<std::uint64_t> a,
                                                 std::optional<std::uint64_t> b) {
  if (a == 0 || b == 0) return 0;
  if (!a || !b || *a > no_more / *b) return std::nullopt;
  return *a * *b;
}

[[nodiscard]] std::optional<std::uint64_t> plus(std::optional<std::uint64_t> a,
                                                std::optional<std::uint64_t> b) {
  if (!a || !b || *a > no_more - *b) return std::nullopt;
  return *a + *b;
}

/// C(n, m), saturating.
[[nodiscard]] std::optional<std::uint64_t> choose(std::uint64_t n, std::uint64_t m) {
  if (m > n) return 0;
  // C(n, i + 1) = C(n, i) * (n - i) / (i + 1), divided before multiplying so that it
  // overflows only when the result does: (i + 1) / gcd divides (n - i).
  std::optional<std::uint64_t> c = 1;
  for (std::uint64_t i = 0; c && i < m; ++i) {
    const std::uint64_t g = std::gcd(*c, i + 1);
    c = times(*c / g, (n - i) / ((i + 1) / g));
  }
  return c;
}

/// R^k, R values of n_i: the n_i of k objects.
[[nodiscard]] std::optional<std::uint64_t> needs_of(const Family& f, std::uint64_t k) {
  std::optional<std::uint64_t> n = 1;
  for (std::uint64_t i = 0; i < k; ++i)
    n = times(n, static_cast<std::uint64_t>(f.need_max - f.need_min + 1));
  return n;
}

/// The family's scenarios with k objects: C(F, k) * R^k.
[[nodiscard]] std::optional<std::uint64_t> scenarios_with(const Family& f, int k) {
  const auto objects = static_cast<std::uint64_t>(k);
  return times(choose(free_count(f), objects), needs_of(f, objects));
}

/// A drawn scenario as a set of placements, ordered as scenarios_of lists the family:
/// fewer objects, then the lower total of n_i, then the cells, then the n_i.
struct Placement {
  int objects = 0, total = 0;
  std::vector<std::size_t> cells;  ///< Free cells (free_cell), ascending.
  std::vector<int> need;           ///< need[i] for cells[i].
  friend auto operator<=>(const Placement&, const Placement&) = default;
};

}  // namespace

Family load_family(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path, 0, "not a readable file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Family f;
  f.layout = parse_scenario(text.str(), path, /*family=*/true);  // Area and agents, checked.
  const toml::table root = toml::parse(text.str(), path);        // Parsed fine just above.
  f.name = f.layout.name;
  const toml::node* table = root.get("family");
  if (table == nullptr || !table->is_table())
    fail(path, root, "a family file needs a [family] table");
  const toml::table& t = *table->as_table();
  for (const auto& [key, node] : t) {
    const std::string_view k = key.str();
    const long n_agents = static_cast<long>(f.layout.subareas.size());
    if (k == "objects") {
      const toml::array* a = node.as_array();
      if (a == nullptr || a->empty()) fail(path, node, "family.objects must be a non-empty array");
      for (const toml::node& e : *a) {
        const int count = static_cast<int>(integer(path, e, "family.objects", 1, 8));
        // Listed twice, a count's scenarios would be checked twice.
        if (std::find(f.object_counts.begin(), f.object_counts.end(), count) !=
            f.object_counts.end())
          fail(path, e, fmt::format("family.objects lists {} twice", count));
        f.object_counts.push_back(count);
      }
    } else if (k == "agents_needed") {
      const toml::array* a = node.as_array();
      if (a == nullptr || a->size() != 2)
        fail(path, node, "family.agents_needed must be [min, max]");
      f.need_min = static_cast<int>(integer(path, *a->get(0), "family.agents_needed", 1, n_agents));
      f.need_max = static_cast<int>(integer(path, *a->get(1), "family.agents_needed", 1, n_agents));
      if (f.need_min > f.need_max) fail(path, node, "family.agents_needed: min above max");
    } else if (k == "to") {
      const toml::array* a = node.as_array();
      if (a == nullptr || a->size() != 2) fail(path, node, "family.to must be [x, y]");
      f.to = {static_cast<int>(integer(path, *a->get(0), "family.to x", 0, f.layout.width - 1)),
              static_cast<int>(integer(path, *a->get(1), "family.to y", 0, f.layout.height - 1))};
    } else if (k == "strategies") {
      f.strategies = strings(path, node, "family.strategies");
      for (const auto& s : f.strategies)
        if (!model::find_strategy(s))
          fail(path, node,
               fmt::format("unknown strategy '{}' (expected {})", s, model::strategy_names()));
    } else if (k == "properties") {
      f.properties = strings(path, node, "family.properties");
      for (const auto& p : f.properties) {
        try {
          (void)properties::select(p);
        } catch (const std::invalid_argument& e) {
          fail(path, node, e.what());
        }
      }
    } else if (k == "semantics") {
      const auto v = node.value_exact<std::string>();
      if (!v || (*v != "sync" && *v != "async"))
        fail(path, node, "family.semantics must be sync or async");
      f.semantics = *v;
    } else if (k == "latency") {
      f.latency = static_cast<int>(integer(path, node, "family.latency", 1, 255));
    } else if (k == "variants") {
      // The readings axis: "defaults", or KEY=VALUE words over the layout's [variants].
      for (const std::string& label : strings(path, node, "family.variants")) {
        Family::Reading r{.label = label, .readings = f.layout.readings};
        std::istringstream words(label);
        for (std::string kv; words >> kv;) {
          if (kv == "defaults") continue;
          const auto eq = kv.find('=');
          if (eq == std::string::npos)
            fail(path, node, fmt::format("family.variants: '{}' is not KEY=VALUE", kv));
          if (const std::string error =
                  model::set_variant(r.readings, kv.substr(0, eq), kv.substr(eq + 1));
              !error.empty())
            fail(path, node, "family.variants: " + error);
        }
        f.readings.push_back(std::move(r));
      }
    } else if (k == "max_states") {
      f.max_states =
          static_cast<std::uint64_t>(integer(path, node, "family.max_states", 1, 1L << 40));
    } else if (k == "time_limit") {
      const auto v = node.value<double>();
      if (!v || !(*v >= 0 && *v <= max_time_limit))
        fail(path, node,
             fmt::format("family.time_limit must be between 0 and {} seconds", max_time_limit));
      f.time_limit = *v;
    } else if (k == "sample") {
      f.sample = static_cast<std::uint64_t>(
          integer(path, node, "family.sample", 1, static_cast<long>(max_sample)));
    } else if (k == "seed") {
      f.seed = static_cast<std::uint64_t>(
          integer(path, node, "family.seed", 0, static_cast<long>(max_seed)));
    } else {
      throw ScenarioError(path, static_cast<long>(key.source().begin.line),
                          fmt::format("unknown key '{}' in [family] (allowed: objects, "
                                      "agents_needed, to, strategies, properties, semantics, "
                                      "latency, max_states, time_limit, sample, seed, variants)",
                                      k));
    }
  }
  if (f.object_counts.empty()) fail(path, t, "[family] needs 'objects'");
  if (!t.contains("agents_needed")) fail(path, t, "[family] needs 'agents_needed'");
  if (!t.contains("to")) fail(path, t, "[family] needs 'to'");
  if (f.semantics == "async" && f.latency != 1)
    fail(path, t, "family.latency applies to sync only");
  const int cells = f.layout.width * f.layout.height - 1;
  for (const int k : f.object_counts)
    if (k > cells) fail(path, t, fmt::format("{} objects do not fit in {} free cells", k, cells));
  if (f.strategies.empty())
    for (const auto& s : model::AllStrategySets::tables) f.strategies.emplace_back(s.name);
  if (f.properties.empty()) f.properties = {"safety", "deadlock", "stuck"};
  if (f.readings.empty()) f.readings.push_back({.label = "", .readings = f.layout.readings});
  return f;
}

FamilyScenarios::FamilyScenarios(const Family& f)
    : f_(f),
      free_(free_count(f)),
      range_(static_cast<std::uint64_t>(f.need_max - f.need_min + 1)),
      counts_(distinct_counts(f)),
      size_(family_size(f)) {
  for (const int k : counts_) {
    std::optional<std::uint64_t> first = 0;
    for (const int listed : f.object_counts) {
      if (listed == k) break;
      first = plus(first, scenarios_with(f, listed));
    }
    listed_first_.push_back(first);
  }
  // ways(m, t) = the sum over the first value v of ways(m - 1, t - v).
  ways_.push_back({1});
  for (int m = 1; !counts_.empty() && m <= counts_.back(); ++m) {
    const auto& shorter = ways_.back();
    std::vector<std::optional<std::uint64_t>> row(shorter.size() + range_ - 1, 0);
    for (std::size_t t = 0; t < shorter.size(); ++t)
      for (std::size_t v = 0; v < range_; ++v) row[t + v] = plus(row[t + v], shorter[t]);
    ways_.push_back(std::move(row));
  }
}

std::optional<std::uint64_t> FamilyScenarios::ways(std::size_t m, std::uint64_t t) const {
  return t < ways_[m].size() ? ways_[m][t] : 0;
}

model::Scenario FamilyScenarios::operator[](std::uint64_t index) const {
  // Count by count, total by total: the block of scenarios with k objects and n_i
  // summing to k * need_min + t holds C(F, k) * ways(k, t), combination by combination
  // (lexicographic), each with its n_i in lexicographic order. Saturated blocks hold
  // every index left, as they are larger than any.
  std::uint64_t r = index;
  for (std::size_t c = 0; c < counts_.size(); ++c) {
    const auto k = static_cast<std::size_t>(counts_[c]);
    const auto combinations = choose(free_, k);
    for (std::uint64_t t = 0; t < ways_[k].size(); ++t) {
      const auto block = times(combinations, ways_[k][t]);
      if (block && r >= *block) {
        r -= *block;
        continue;
      }
      const auto per = ways_[k][t];
      const std::uint64_t combination = per ? r / *per : 0;
      std::uint64_t rank = combination, need_rank = per ? r % *per : r;
      // The combination of rank `rank`: each cell the last c with at most `rank` of the
      // combinations left starting before it, C(F - lo, m) - C(F - c, m) (the combinatorial
      // number system, Knuth, TAOCP 7.2.1.3), found by bisection while C(F - lo, m) fits,
      // else one c at a time, each skipping the C(F - 1 - c, m - 1) starting at c.
      std::vector<std::size_t> cells;
      for (std::uint64_t lo = 0, m = k; m > 0; --m) {
        std::uint64_t at = lo;
        if (const auto all = choose(free_ - lo, m)) {
          const auto keeps = [&](std::uint64_t first) {
            return *choose(free_ - first, m) >= *all - rank;
          };
          // The first c in (lo, F - m] that keeps not (by hand: clang 14 cannot take
          // libstdc++ 12's iota_view into partition_point).
          std::uint64_t first = lo + 1, last = free_ - m + 1;
          while (first < last) {
            const std::uint64_t mid = first + (last - first) / 2;
            if (keeps(mid))
              first = mid + 1;
            else
              last = mid;
          }
          at = first - 1;
          rank -= *all - *choose(free_ - at, m);
        } else {
          for (auto skip = choose(free_ - 1 - at, m - 1); skip && *skip <= rank;
               skip = choose(free_ - 1 - at, m - 1)) {
            rank -= *skip;
            ++at;
          }
        }
        cells.push_back(at);
        lo = at + 1;
      }
      // The n_i likewise: each the least value v with need_rank below the vectors that
      // start with at most v, ways(k - 1 - i, left - v) starting with v.
      std::vector<int> need;
      std::optional<std::uint64_t> odometer = 0;  // The n_i as digits base R.
      for (std::uint64_t i = 0, left = t; i < k; ++i) {
        std::uint64_t v = 0;
        for (auto w = ways(k - 1 - i, left); w && *w <= need_rank; w = ways(k - 1 - i, left - ++v))
          need_rank -= *w;
        left -= v;
        need.push_back(f_.need_min + static_cast<int>(v));
        odometer = plus(times(odometer, range_), v);
      }
      const auto listed =
          plus(plus(listed_first_[c], times(combination, needs_of(f_, k))), odometer);
      return scenario(f_, cells, need,
                      listed ? fmt::format("{}-{}", f_.name, *listed + 1)
                             : fmt::format("{}-sorted-{}", f_.name, index + 1));
    }
  }
  throw std::out_of_range(fmt::format("{}: no scenario {} in the family", f_.name, index));
}

std::vector<model::Scenario> scenarios_of(const Family& f) {
  const FamilyScenarios all(f);
  if (!all.size()) throw std::length_error(f.name + ": more than 2^64 - 1 scenarios to list");
  std::vector<model::Scenario> out;
  for (std::uint64_t i = 0; i < *all.size(); ++i) out.push_back(all[i]);
  return out;
}

std::optional<std::uint64_t> family_size(const Family& f) {
  std::optional<std::uint64_t> total = 0;
  for (const int k : distinct_counts(f)) total = plus(total, scenarios_with(f, k));
  return total;
}

std::vector<model::Scenario> sample_of(const Family& f, std::uint64_t k, std::uint64_t seed) {
  const auto size = family_size(f);
  if (size && k >= *size)
    throw std::logic_error("sample_of: the sample must be smaller than the family");
  const std::uint64_t free = free_count(f);
  const std::vector<int> counts = distinct_counts(f);
  // Weights: the scenarios of each count. Past 2^64 - 1 in all, a count with more than that
  // weighs as if it had that many, each weight divided by the number of counts to fit.
  std::vector<std::uint64_t> weight;
  for (const int c : counts) weight.push_back(scenarios_with(f, c).value_or(no_more));
  if (!size)
    for (auto& w : weight) w /= counts.size();
  const std::uint64_t all = std::accumulate(weight.begin(), weight.end(), std::uint64_t{0});

  checker::Random rng(seed);  // Fixed by the seed with every standard library.
  std::set<Placement> drawn;  // Ordered as scenarios_of orders the family: smallest first.
  while (drawn.size() < k) {
    std::uint64_t r = rng.below(all);
    std::size_t c = 0;
    while (r >= weight[c]) r -= weight[c++];
    const auto n = static_cast<std::size_t>(counts[c]);
    Placement p{.objects = counts[c]};
    while (p.cells.size() < n) {  // n distinct free cells, as a set: sorted.
      const std::size_t cell = rng.below(free);
      if (std::find(p.cells.begin(), p.cells.end(), cell) == p.cells.end()) p.cells.push_back(cell);
    }
    std::sort(p.cells.begin(), p.cells.end());
    const auto range = static_cast<std::uint64_t>(f.need_max - f.need_min + 1);
    for (std::size_t i = 0; i < n; ++i) {
      p.need.push_back(f.need_min + static_cast<int>(rng.below(range)));
      p.total += p.need.back();
    }
    drawn.insert(std::move(p));  // A duplicate is not inserted, and so redrawn.
  }
  std::vector<model::Scenario> out;
  for (const Placement& p : drawn)
    out.push_back(
        scenario(f, p.cells, p.need, fmt::format("{}-seed{}-{}", f.name, seed, out.size() + 1)));
  return out;
}

}  // namespace sortcheck::config
