#pragma once
/// One run's configuration, parsed and validated once: the scenario, the strategy set, the
/// model's options (semantics, latency, readings, monitors), the property selection and the
/// search's options. `check`, `replay`, `sweep`, `simulate`, the C++ API, the tests and the
/// benchmarks all build their models from a RunConfig, so one setting means one thing
/// everywhere (docs/cli.md).

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "checker/options.hpp"
#include "model/object_sorting_model.hpp"
#include "model/readings.hpp"
#include "model/scenario.hpp"
#include "model/strategies/strategy_set.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::config {

/// A setting that cannot be used (exit 2). `what()` names the option or field and the rule.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A run's settings as text, as the command line, a trace's header or a family file name
/// them (docs/cli.md "check"). configure() validates them.
struct RunSettings {
  std::string strategy = "base";
  std::string semantics = "sync";
  int latency = 1;  ///< sync only: messages arrive 1..latency time units after sending.
  std::string detection = "timeout";  ///< `detection` set only: timeout|probe (Lin & Hsu §4.1).
  /// KEY=VALUE readings (model/readings.hpp), applied over the scenario's [variants].
  std::vector<std::string> variants;
  /// A `--property` list; `all` under async leaves out the clock-reading claims, with a note.
  std::string properties = "safety,stuck";
  /// Keep the timed claims' monitors although no selected property needs them (a trace
  /// recorded with them replays only with them).
  bool monitors = false;
  int inbox_capacity = 0;  ///< 0 = the scenario's, or the default.
  // The search (checker/options.hpp): bounds of 0 are none.
  std::string search = "bfs";  ///< bfs|dfs
  std::uint64_t max_states = 0;
  double time_limit = 0;  ///< Seconds.
  std::uint64_t memory_limit_mb = 0;
  unsigned threads = 1;  ///< 0 = all cores (at most max_threads); DFS runs on one.
  /// The visited set: exact|hash-compaction|bitstate (docs/approximate.md); `swarm` > 0
  /// runs that many bitstate workers (and needs a time limit); `bits`: bitstate's array
  /// holds 2^bits bits (0 = 30); `seed`: the approximate searches' hashes and orders.
  std::string store = "exact";
  /// `store` was named (`--store`): `--store exact` with `--swarm` is refused, not ignored.
  bool store_named = false;
  unsigned bits = 0;
  unsigned swarm = 0;
  std::uint64_t seed = 1;
  /// `--reduce`: unset, partial-order reduction where it preserves every selected property
  /// (async semantics, no timed claim, the readings its sets cover), else none. Decided by
  /// configure() into RunConfig::search.reduce, for every command and the C++ API alike.
  std::optional<checker::Reduction> reduce;
  /// `--race`: with two or more threads and the exact breadth-first search, a depth-first
  /// worker looks for a counterexample beside it for the first this many seconds
  /// (checker/race.hpp); 0: none.
  double race = 10;
  /// How messages name the approximate search asked for: "--swarm" or "--store NAME".
  [[nodiscard]] std::string approximate_mode() const {
    return swarm > 0 ? "--swarm" : "--store " + store;
  }
};

/// The most worker threads a run takes (`--threads`, and `0` on a larger machine): more
/// than the cores of the machines sortcheck runs on, and, at Linux's default 8 MiB stack,
/// 2 GiB of address space. Results do not depend on the count, so more would only cost.
inline constexpr unsigned max_threads = 256;

/// `--threads N` checked against max_threads before any thread starts: N, or every core
/// (at most max_threads) for 0. Throws ConfigError naming `option`.
[[nodiscard]] unsigned thread_count(unsigned requested, const char* option = "--threads");

/// A validated run: everything a model, its properties and a search are built from.
struct RunConfig {
  model::Scenario scenario;  ///< With the settings' inbox capacity applied.
  model::StrategyTable strategy;
  model::ModelOptions model;  ///< Readings: the scenario's [variants], then the settings'.
  properties::Selection selection;
  checker::CheckOptions search;  ///< Bounds, order, threads; no progress sink, no graph.
  /// What the settings leave unchecked or without effect, one line each, for stderr.
  std::vector<std::string> notes;

  [[nodiscard]] model::ObjectSortingModel build() const;
  /// The same options over another scenario (sweeps and random runs: one configuration,
  /// many scenarios).
  [[nodiscard]] model::ObjectSortingModel build(model::Scenario other) const;
  [[nodiscard]] std::span<const properties::Property> properties() const {
    return selection.properties;
  }
};

/// Validates `settings` over `scenario`; `extra` adds strategy sets to the registry's, by name.
/// Throws ConfigError, naming the setting.
[[nodiscard]] RunConfig configure(model::Scenario scenario, const RunSettings& settings,
                                  std::span<const model::StrategyTable> extra = {});
/// The same under the set `strategy` itself, whatever `settings.strategy` names (a user's
/// own set may share a name with the registry's).
[[nodiscard]] RunConfig configure(model::Scenario scenario, model::StrategyTable strategy,
                                  const RunSettings& settings);

/// The registry's set called `name`, else one of `extra`'s. Throws ConfigError.
[[nodiscard]] model::StrategyTable strategy_named(const std::string& name,
                                                  std::span<const model::StrategyTable> extra = {});
/// "sync" or "async". Throws ConfigError.
[[nodiscard]] model::Semantics semantics_named(const std::string& name);
[[nodiscard]] constexpr const char* semantics_name(model::Semantics s) {
  return s == model::Semantics::Sync ? "sync" : "async";
}

/// "defaults" or the readings that differ from them, for summaries.
[[nodiscard]] std::string readings_text(const model::Readings& r);

}  // namespace sortcheck::config
