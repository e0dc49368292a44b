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

/// Every cell but the destination, in the order scenarios are listed: row by row.
[[nodiscard]] std::vector<model::Cell> free_cells(const Family& f) {
  std::vector<model::Cell> free;
  for (int y = 0; y < f.layout.height; ++y)
    for (int x = 0; x < f.layout.width; ++x)
      if (model::Cell{x, y} != f.to) free.push_back({x, y});
  return free;
}

/// The family's scenario with objects on free[at[i]], each needing need[i] agents.
[[nodiscard]] model::Scenario scenario(const Family& f, const std::vector<model::Cell>& free,
                                       const std::vector<std::size_t>& at,
                                       const std::vector<int>& need, std::string name) {
  model::Scenario s = f.layout;
  for (std::size_t i = 0; i < at.size(); ++i) s.objects.push_back({free[at[i]], f.to, need[i]});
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

[[nodiscard]] std::optional<std::uint64_t> times(std::optional<std::uint64_t> a, std::uint64_t b) {
  if (!a || (b != 0 && *a > no_more / b)) return std::nullopt;
  return *a * b;
}

[[nodiscard]] std::optional<std::uint64_t> plus(std::optional<std::uint64_t> a,
                                                std::optional<std::uint64_t> b) {
  if (!a || !b || *a > no_more - *b) return std::nullopt;
  return *a + *b;
}

/// The family's scenarios with k objects among `cells` free cells: C(cells, k) * R^k.
[[nodiscard]] std::optional<std::uint64_t> scenarios_with(const Family& f, std::uint64_t cells,
                                                          int k) {
  // C(cells, i + 1) = C(cells, i) * (cells - i) / (i + 1), divided before multiplying
  // so that it overflows only when the result does: (i + 1) / gcd divides (cells - i).
  std::optional<std::uint64_t> n = 1;
  for (std::uint64_t i = 0; n && i < static_cast<std::uint64_t>(k); ++i) {
    const std::uint64_t g = std::gcd(*n, i + 1);
    n = times(*n / g, (cells - i) / ((i + 1) / g));
  }
  for (int i = 0; i < k; ++i) n = times(n, static_cast<std::uint64_t>(f.need_max - f.need_min + 1));
  return n;
}

/// A drawn scenario as a set of placements, ordered as scenarios_of lists the family:
/// fewer objects, then the lower total of n_i, then the cells, then the n_i.
struct Placement {
  int objects = 0, total = 0;
  std::vector<std::size_t> cells;  ///< Indices into free_cells, ascending.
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
      for (const toml::node& e : *a)
        f.object_counts.push_back(static_cast<int>(integer(path, e, "family.objects", 1, 8)));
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

std::vector<model::Scenario> scenarios_of(const Family& f) {
  const std::vector<model::Cell> free = free_cells(f);
  struct Keyed {
    int objects, total;
    std::size_t order;
    model::Scenario s;
  };
  std::vector<Keyed> all;
  for (const int k : f.object_counts) {
    // Every k-subset of the free cells (as a selection mask) ...
    std::vector<bool> pick(free.size(), false);
    std::fill(pick.begin(), pick.begin() + k, true);
    do {
      std::vector<std::size_t> at;
      for (std::size_t i = 0; i < free.size(); ++i)
        if (pick[i]) at.push_back(i);
      // ... with every n_i in range, as an odometer.
      std::vector<int> need(static_cast<std::size_t>(k), f.need_min);
      for (;;) {
        const int total = std::accumulate(need.begin(), need.end(), 0);
        all.push_back({k, total, all.size(),
                       scenario(f, free, at, need, fmt::format("{}-{}", f.name, all.size() + 1))});
        int i = k - 1;
        while (i >= 0 && need[i] == f.need_max) need[i--] = f.need_min;
        if (i < 0) break;
        ++need[i];
      }
    } while (std::prev_permutation(pick.begin(), pick.end()));
  }
  std::stable_sort(all.begin(), all.end(), [](const Keyed& a, const Keyed& b) {
    return std::tie(a.objects, a.total, a.order) < std::tie(b.objects, b.total, b.order);
  });
  std::vector<model::Scenario> out;
  for (auto& k : all) out.push_back(std::move(k.s));
  return out;
}

std::optional<std::uint64_t> family_size(const Family& f) {
  const std::uint64_t cells = free_cells(f).size();
  std::optional<std::uint64_t> total = 0;
  for (const int k : distinct_counts(f)) total = plus(total, scenarios_with(f, cells, k));
  return total;
}

std::vector<model::Scenario> sample_of(const Family& f, std::uint64_t k, std::uint64_t seed) {
  const auto size = family_size(f);
  if (size && k >= *size)
    throw std::logic_error("sample_of: the sample must be smaller than the family");
  const std::vector<model::Cell> free = free_cells(f);
  const std::vector<int> counts = distinct_counts(f);
  // Weights: the scenarios of each count. Past 2^64 - 1 in all, a count with more than that
  // weighs as if it had that many, each weight divided by the number of counts to fit.
  std::vector<std::uint64_t> weight;
  for (const int c : counts) weight.push_back(scenarios_with(f, free.size(), c).value_or(no_more));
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
      const std::size_t cell = rng.below(free.size());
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
    out.push_back(scenario(f, free, p.cells, p.need,
                           fmt::format("{}-seed{}-{}", f.name, seed, out.size() + 1)));
  return out;
}

}  // namespace sortcheck::config
