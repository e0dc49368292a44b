/// Whole explorations of scenario files under strategy `base`: states per second, bytes
/// per stored state, and seconds to a verdict.
///
/// Throughput cases check `safety` only, so they walk the whole space (or up to their
/// `max_states` bound) instead of stopping at the §4 deadlock; verdict cases check
/// `safety,deadlock,stuck` and time the search to its first violation. A bounded case
/// says so in its name (`max_states:N`), in its label and in its `complete` counter (0).
/// A case whose verdict differs from the expected one is reported as an error: its
/// figures would measure a different search.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "checker/explorer.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "model/object_sorting_model.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace {

using sortcheck::checker::CheckResult;
using sortcheck::checker::Verdict;
using sortcheck::model::ObjectSortingModel;
using sortcheck::model::Semantics;

/// One benchmarked exploration.
struct Case {
  const char* scenario;  ///< Relative to the source tree.
  Semantics semantics;
  const char* properties;        ///< A `--property` list.
  std::uint64_t max_states = 0;  ///< 0: the whole reachable space.
  Verdict expected = Verdict::Holds;
  bool big = false;  ///< Seconds per run: a few fixed iterations.
  const char* strategy = "base";
  /// Partial-order reduction (docs/reduction.md); the case also runs once unreduced and
  /// reports `state_ratio`, reduced over unreduced states.
  bool reduce = false;
};

constexpr Case cases[] = {
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Sync,
     .properties = "safety"},
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Async,
     .properties = "safety",
     .max_states = 2'000'000,
     .expected = Verdict::Incomplete,
     .big = true},
    {.scenario = "bench/scenarios/five-agents-four-objects.toml",
     .semantics = Semantics::Sync,
     .properties = "safety"},
    {.scenario = "bench/scenarios/five-agents-four-objects.toml",
     .semantics = Semantics::Async,
     .properties = "safety",
     .max_states = 2'000'000,
     .expected = Verdict::Incomplete,
     .big = true},
    // Seconds to the paper's §4 deadlock.
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Sync,
     .properties = "safety,deadlock,stuck",
     .expected = Verdict::Violated},
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Async,
     .properties = "safety,deadlock,stuck",
     .expected = Verdict::Violated,
     .big = true},
    // The schemes (Lin & Hsu §4): detection's whole sync space, and seconds to the async
    // counterexamples of docs/findings.md.
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Sync,
     .properties = "safety,stuck,termination",
     .strategy = "detection"},
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Async,
     .properties = "safety,deadlock,stuck",
     .expected = Verdict::Violated,
     .big = true,
     .strategy = "priority"},
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Async,
     .properties = "safety,stuck",
     .expected = Verdict::Violated,
     .big = true,
     .strategy = "feasible"},
    // Partial-order reduction: the §4 deadlock, and the async verdicts of the schemes.
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Async,
     .properties = "safety,deadlock,stuck",
     .expected = Verdict::Violated,
     .big = true,
     .reduce = true},
    {.scenario = "examples/paper-section4.toml",
     .semantics = Semantics::Async,
     .properties = "safety",
     .max_states = 2'000'000,
     .expected = Verdict::Incomplete,
     .big = true,
     .reduce = true},
    // Seconds to the first async verdict on a 4-agent example that only the reduction
    // reaches (docs/findings.md); its unreduced run is bounded to keep the case short.
    {.scenario = "examples/infeasible-4-4.toml",
     .semantics = Semantics::Async,
     .properties = "safety,stuck",
     .expected = Verdict::Holds,
     .big = true,
     .strategy = "priority",
     .reduce = true},
};

/// A case's configuration and model, loaded once, as `check` builds them.
struct Loaded {
  sortcheck::config::RunConfig config;
  ObjectSortingModel model;
};

/// Loads `c`, or marks the benchmark as skipped with the reason and returns nothing.
[[nodiscard]] std::optional<Loaded> load_case(benchmark::State& state, const Case& c) {
  try {
    auto config = sortcheck::config::configure(
        sortcheck::config::load_scenario(std::string(SORTCHECK_SOURCE_DIR) + "/" + c.scenario),
        {.strategy = c.strategy,
         .semantics = sortcheck::config::semantics_name(c.semantics),
         .properties = c.properties});
    auto model = config.build();
    return Loaded{std::move(config), std::move(model)};
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return std::nullopt;
  }
}

/// "holds", "violated: deadlock", "bounded (max-states 2000000): incomplete".
[[nodiscard]] std::string label_of(const Case& c, const CheckResult& r) {
  std::string label = sortcheck::checker::verdict_name(r.verdict);
  if (r.verdict == Verdict::Violated) label += ": " + r.property;
  if (r.verdict == Verdict::Incomplete)
    label = std::string("bounded (") + sortcheck::checker::stop_name(r.stop) + ")";
  if (c.max_states != 0) label += " max_states=" + std::to_string(c.max_states);
  return label;
}

void report(benchmark::State& state, const CheckResult& last, double states, double seconds) {
  using benchmark::Counter;
  const auto& st = last.stats;
  const double n = st.states > 0 ? static_cast<double>(st.states) : 1.0;
  const double per_state = static_cast<double>(st.store_bytes) / n;
  const double encoded_per_state = static_cast<double>(st.payload_bytes) / n;
  state.counters["states"] = Counter(static_cast<double>(st.states));
  state.counters["transitions"] = Counter(static_cast<double>(st.transitions));
  state.counters["states_per_second"] = Counter(seconds > 0 ? states / seconds : 0.0);
  state.counters["bytes_per_state"] = Counter(per_state);
  // The store keeps each distinct part once (docs/model.md "State encoding"): these bytes
  // are what the parts themselves take, per state.
  state.counters["part_bytes_per_state"] = Counter(encoded_per_state);
  state.counters["complete"] = Counter(last.verdict == Verdict::Incomplete ? 0.0 : 1.0);
}

/// Explores `c` once per iteration; the explorer's own seconds give states/s.
void explore_case(benchmark::State& state, const Case& c) {
  auto loaded = load_case(state, c);
  if (!loaded) return;
  const ObjectSortingModel* model = &loaded->model;
  const std::span<const sortcheck::properties::Property> properties(loaded->config.properties());
  const sortcheck::checker::CheckOptions options{
      .max_states = c.max_states,
      .reduce =
          c.reduce ? sortcheck::checker::Reduction::Por : sortcheck::checker::Reduction::None};
  CheckResult last;
  double states = 0, seconds = 0;
  for (auto _ : state) {
    last = sortcheck::checker::explore(*model, properties, options);
    benchmark::DoNotOptimize(last.stats.states);
    states += static_cast<double>(last.stats.states);
    seconds += last.stats.seconds;
  }
  if (last.verdict != c.expected) {
    state.SkipWithError(("unexpected verdict: " + label_of(c, last) + ", expected " +
                         sortcheck::checker::verdict_name(c.expected))
                            .c_str());
    return;
  }
  report(state, last, states, seconds);
  if (c.reduce) {
    auto unreduced_options = options;
    unreduced_options.reduce = sortcheck::checker::Reduction::None;
    if (unreduced_options.max_states == 0) unreduced_options.max_states = 4 * last.stats.states;
    const auto full = sortcheck::checker::explore(*model, properties, unreduced_options);
    state.counters["unreduced_complete"] =
        benchmark::Counter(full.verdict == Verdict::Incomplete ? 0.0 : 1.0);
    state.counters["unreduced_states"] = benchmark::Counter(static_cast<double>(full.stats.states));
    state.counters["state_ratio"] = benchmark::Counter(static_cast<double>(last.stats.states) /
                                                       static_cast<double>(full.stats.states));
    state.counters["reduced_expansions"] =
        benchmark::Counter(static_cast<double>(last.stats.reduced_expanded) /
                           static_cast<double>(std::max<std::uint64_t>(1, last.stats.expanded)));
  }
  state.SetLabel(label_of(c, last));
}

/// "explore/paper-section4/async/safety/max_states:2000000".
[[nodiscard]] std::string name_of(const Case& c) {
  std::string file = c.scenario;
  file = file.substr(file.rfind('/') + 1);
  file = file.substr(0, file.rfind(".toml"));
  std::string props = c.properties;
  for (char& ch : props)
    if (ch == ',') ch = '+';
  std::string name = "explore/" + file + "/" +
                     (std::string_view(c.strategy) == "base" ? "" : std::string(c.strategy) + "/") +
                     std::string(sortcheck::model::semantics_name(c.semantics)) + "/" + props;
  if (c.max_states != 0) name += "/max_states:" + std::to_string(c.max_states);
  if (c.reduce) name += "/por";
  return name;
}

void register_cases() {
  for (const Case& c : cases) {
    auto* b = benchmark::RegisterBenchmark(name_of(c).c_str(), explore_case, c);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
    if (c.big) b->Iterations(3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_cases();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// ---- The parallel search (CheckOptions::threads): 1 thread against 2 on the same run ----
// Self-contained (its own includes), so the cases above can change independently.

#include <algorithm>
#include <vector>

namespace {

/// The async §4 case, safety only, up to 2 M states: the throughput cases below.
constexpr Case section4_async_2m{.scenario = "examples/paper-section4.toml",
                                 .semantics = Semantics::Async,
                                 .properties = "safety",
                                 .max_states = 2'000'000,
                                 .expected = Verdict::Incomplete};

/// Explores the async §4 case up to 2 M states (unreduced) at 1 and then 2 threads, each
/// iteration; reports both rates, each per core, the store's bytes per state at each, and
/// the median speedup of the explorer's own seconds.
void explore_threads_1_vs_2(benchmark::State& state) {
  const Case& c = section4_async_2m;
  auto loaded = load_case(state, c);
  if (!loaded) return;
  const ObjectSortingModel* model = &loaded->model;
  const std::span<const sortcheck::properties::Property> properties(loaded->config.properties());
  std::vector<double> ratios;
  double rate[2] = {0, 0}, bytes[2] = {0, 0};
  std::uint64_t states[2] = {0, 0};
  for (auto _ : state) {
    double seconds[2] = {0, 0};
    for (unsigned t = 1; t <= 2; ++t) {
      const auto r = sortcheck::checker::explore(*model, properties,
                                                 {.max_states = c.max_states, .threads = t});
      if (r.verdict != c.expected) {
        state.SkipWithError(("unexpected verdict: " + label_of(c, r)).c_str());
        return;
      }
      seconds[t - 1] = r.stats.seconds;
      states[t - 1] = r.stats.states;
      bytes[t - 1] = static_cast<double>(r.stats.store_bytes) / static_cast<double>(r.stats.states);
      rate[t - 1] += r.stats.states_per_second();
    }
    ratios.push_back(seconds[1] > 0 ? seconds[0] / seconds[1] : 0.0);
  }
  std::sort(ratios.begin(), ratios.end());
  const auto n = static_cast<double>(ratios.size());
  state.counters["states_1"] = benchmark::Counter(static_cast<double>(states[0]));
  state.counters["states_2"] = benchmark::Counter(static_cast<double>(states[1]));
  state.counters["states_per_second_1"] = benchmark::Counter(rate[0] / n);
  state.counters["states_per_second_2"] = benchmark::Counter(rate[1] / n);
  state.counters["states_per_second_per_core_1"] = benchmark::Counter(rate[0] / n);
  state.counters["states_per_second_per_core_2"] = benchmark::Counter(rate[1] / n / 2);
  state.counters["bytes_per_state_1"] = benchmark::Counter(bytes[0]);
  state.counters["bytes_per_state_2"] = benchmark::Counter(bytes[1]);
  state.counters["speedup_median"] = benchmark::Counter(ratios[ratios.size() / 2]);
  state.SetLabel("bounded (max-states) max_states=2000000, threads 1 vs 2");
}

/// Registers a whole-run case of three iterations at start-up, so `main` needs no change.
bool register_three_runs(const char* name, void (*run)(benchmark::State&)) {
  benchmark::RegisterBenchmark(name, run)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(3);
  return true;
}

[[maybe_unused]] const bool threads_registered =
    register_three_runs("explore_threads/paper-section4/async/safety/max_states:2000000/1_vs_2",
                        explore_threads_1_vs_2);

}  // namespace

// ---- The visited sets (CheckOptions::store): exact, hash compaction, bitstate ----

namespace {

/// The async §4 case up to 2 M states with each store, each iteration: states/s and bytes
/// per state side by side. The exact store is breadth first, the approximate ones depth
/// first (docs/approximate.md), so each stores 2 M states, not the same ones.
void explore_stores(benchmark::State& state) {
  using sortcheck::checker::StoreKind;
  const Case& c = section4_async_2m;
  auto loaded = load_case(state, c);
  if (!loaded) return;
  const std::span<const sortcheck::properties::Property> properties(loaded->config.properties());
  constexpr std::array<std::pair<StoreKind, const char*>, 3> stores{
      {{StoreKind::Exact, "exact"},
       {StoreKind::HashCompaction, "hash_compaction"},
       {StoreKind::Bitstate, "bitstate"}}};
  std::array<std::vector<double>, 3> rates;
  std::array<double, 3> bytes{};
  for (auto _ : state)
    for (std::size_t k = 0; k < stores.size(); ++k) {
      // 2^27 bits (16 MiB) for 2 M states: 64 bits a state, about 9% full at the end.
      const auto r = sortcheck::checker::explore(
          loaded->model, properties,
          {.max_states = c.max_states, .store = stores[k].first, .bitstate_log2_bits = 27});
      if (r.verdict != c.expected || r.stats.states != c.max_states) {
        state.SkipWithError(("unexpected verdict: " + label_of(c, r)).c_str());
        return;
      }
      rates[k].push_back(r.stats.states_per_second());
      bytes[k] = static_cast<double>(r.stats.store_bytes) / static_cast<double>(r.stats.states);
    }
  for (std::size_t k = 0; k < stores.size(); ++k) {
    std::sort(rates[k].begin(), rates[k].end());
    const std::string name = stores[k].second;
    state.counters["states_per_second_" + name] = benchmark::Counter(rates[k][rates[k].size() / 2]);
    state.counters["bytes_per_state_" + name] = benchmark::Counter(bytes[k]);
  }
  state.SetLabel("bounded (max-states) max_states=2000000; medians; bitstate 2^27 bits");
}

[[maybe_unused]] const bool stores_registered = register_three_runs(
    "explore_stores/paper-section4/async/safety/max_states:2000000", explore_stores);

}  // namespace
