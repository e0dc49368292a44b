#include "cli/family.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/scenario_file.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::cli {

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
    } else {
      throw ScenarioError(path, static_cast<long>(key.source().begin.line),
                          fmt::format("unknown key '{}' in [family] (allowed: objects, "
                                      "agents_needed, to, strategies, properties, semantics, "
                                      "latency, max_states, variants)",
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
  std::vector<model::Cell> free;
  for (int y = 0; y < f.layout.height; ++y)
    for (int x = 0; x < f.layout.width; ++x)
      if (model::Cell{x, y} != f.to) free.push_back({x, y});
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
      std::vector<model::Cell> at;
      for (std::size_t i = 0; i < free.size(); ++i)
        if (pick[i]) at.push_back(free[i]);
      // ... with every n_i in range, as an odometer.
      std::vector<int> need(static_cast<std::size_t>(k), f.need_min);
      for (;;) {
        model::Scenario s = f.layout;
        int total = 0;
        for (int i = 0; i < k; ++i) {
          s.objects.push_back({at[i], f.to, need[i]});
          total += need[i];
        }
        s.name = fmt::format("{}-{}", f.name, all.size() + 1);
        all.push_back({k, total, all.size(), std::move(s)});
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

}  // namespace sortcheck::cli
