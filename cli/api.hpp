#pragma once
/// sortcheck as a library: check a scenario under a strategy set of your own, from C++.
///
///     #include <sortcheck/api.hpp>
///     sortcheck::Check c{.scenario = sortcheck::load_scenario("my.toml"),
///                        .strategy = sortcheck::model::table_of<MySet>()};
///     const sortcheck::Report r = sortcheck::check(c);
///     if (r.verdict != sortcheck::Verdict::Holds) std::cout << r.trace;
///
/// A strategy set is any type satisfying model::StrategySet (model/strategies/
/// strategy_set.hpp); `table_of<S>()` erases it, so no registry is edited. docs/api.md.

#include <cstdint>
#include <optional>
#include <string>

#include "checker/options.hpp"
#include "checker/path.hpp"
#include "model/object_sorting_model.hpp"
#include "model/scenario.hpp"
#include "model/strategies/strategy_set.hpp"

namespace sortcheck {

using checker::Verdict;

/// One check: what the command line's `check` takes, as values.
struct Check {
  model::Scenario scenario;
  model::StrategyTable strategy;
  model::Semantics semantics = model::Semantics::Sync;
  int latency = 1;                          ///< sync only.
  model::Readings readings{};               ///< Over the scenario's own [variants] it replaces.
  std::string properties = "safety,stuck";  ///< As `--property`.
  std::uint64_t max_states = 0;             ///< 0: none. Reaching it is Incomplete.
  double time_limit_seconds = 0;            ///< 0: none.
  std::uint64_t memory_limit_mb = 0;        ///< 0: none.
  /// As `--store`, `--bits`, `--swarm`, `--seed` (docs/approximate.md): an approximate
  /// store never reports Holds; a violation it finds is real.
  std::string store = "exact";
  unsigned bits = 0;
  unsigned swarm = 0;
  std::uint64_t seed = 1;
  /// As `--reduce`; unset, the command line's default: partial-order reduction wherever it
  /// preserves every selected property (async), else none.
  std::optional<checker::Reduction> reduce;
};

/// What it found.
struct Report {
  Verdict verdict = Verdict::Holds;
  std::string property;  ///< The violated property, if any.
  std::uint64_t states = 0, transitions = 0;
  checker::Reduction reduction = checker::Reduction::None;  ///< The reduction that ran.
  /// The counterexample, else a shortest finishing run (if one was found).
  std::optional<checker::Path<model::ObjectSortingModel>> run;
  std::string trace;    ///< The readable trace of `run` (cli.md), "" if there is none.
  std::string summary;  ///< One line: verdict, property, states.
  /// What an approximate store may have missed; unset for the exact one.
  std::optional<checker::Approximation> approximation;
};

/// Loads a scenario file (cli.md "Scenario files"). Throws config::ScenarioError.
[[nodiscard]] model::Scenario load_scenario(const std::string& path);

/// Explores every reachable state (of the reduced space where `reduce` runs: the same
/// verdicts, docs/reduction.md) and replays the reported run. Throws config::ConfigError for
/// settings that cannot be used (an unknown property, a latency under async), std::invalid_argument
/// for a scenario the model refuses.
[[nodiscard]] Report check(const Check& c);

}  // namespace sortcheck
