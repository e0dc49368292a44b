#include "config/run_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <thread>

#include "checker/bounds.hpp"
#include "checker/process_memory.hpp"
#include "model/strategies/registry.hpp"

namespace sortcheck::config {

model::StrategyTable strategy_named(const std::string& name,
                                    std::span<const model::StrategyTable> extra) {
  if (const auto s = model::find_strategy(name)) return *s;
  for (const auto& t : extra)
    if (t.name == name) return t;
  throw ConfigError(
      fmt::format("unknown strategy '{}' (expected {})", name, model::strategy_names()));
}

model::Semantics semantics_named(const std::string& name) {
  if (name == "sync") return model::Semantics::Sync;
  if (name == "async") return model::Semantics::Async;
  throw ConfigError(fmt::format("unknown semantics '{}' (expected sync|async)", name));
}

std::string readings_text(const model::Readings& r) {
  const auto changed = model::non_default_readings(r);
  return changed.empty() ? std::string("defaults") : fmt::format("{}", fmt::join(changed, " "));
}

namespace {

/// The file's [variants], then `detection`, then each KEY=VALUE in order.
[[nodiscard]] model::Readings readings_of(const RunSettings& s, const model::Readings& file,
                                          const model::StrategyTable& strategy,
                                          std::vector<std::string>& notes) {
  model::Readings r = file;
  if (s.detection != "timeout") {
    if (const std::string error = model::set_variant(r, "detection", s.detection); !error.empty())
      throw ConfigError(
          fmt::format("unknown detection '{}' (expected timeout|probe|ideal)", s.detection));
  }
  for (const std::string& kv : s.variants) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(
          fmt::format("--variant {}: expected KEY=VALUE (see 'sortcheck variants')", kv));
    if (const std::string error = model::set_variant(r, kv.substr(0, eq), kv.substr(eq + 1));
        !error.empty())
      throw ConfigError("--variant " + kv + ": " + error);
  }
  if (r.detection != model::DetectionMode::Timeout && !strategy.declares("detection"))
    throw ConfigError(
        "--detection applies to --strategy detection only (as does variant detection)");
  // A reading of another strategy set's rule changes nothing here: say so.
  const model::Readings defaults;
  if (r.priority_leave != defaults.priority_leave && strategy.name != "priority")
    notes.emplace_back("variant priority-leave applies to --strategy priority; no effect here");
  if (r.nested_leave != defaults.nested_leave && strategy.name != "priority" &&
      strategy.name != "feasible")
    notes.emplace_back(
        "variant nested-leave applies to --strategy priority and feasible; no effect here");
  if (r.feasible_l != defaults.feasible_l && strategy.name != "feasible")
    notes.emplace_back("variant feasible-l applies to --strategy feasible; no effect here");
  // The readings a set's waiting scheme declares (`detection`'s refused above).
  for (const model::StrategyTable& owner : model::AllStrategySets::tables) {
    if (owner.scheme == nullptr) continue;
    for (const std::string_view key : owner.scheme->readings)
      if (key != "detection" && !strategy.declares(key) &&
          model::variant_value(r, key) != model::variant_value(defaults, key))
        notes.push_back(
            fmt::format("variant {} applies to --strategy {}; no effect here", key, owner.name));
  }
  return r;
}

/// The bitstate arrays `s` allocates (a swarm's workers' and its coverage array), checked
/// before they are: refused when they would not fit (checker::allocation_refusal()).
void check_bit_arrays(const RunSettings& s, const checker::CheckOptions& search) {
  const std::uint64_t one = ((std::uint64_t{1} << search.bitstate_log2_bits) / 64 + 1) * 8;
  const std::uint64_t arrays = s.swarm > 0 ? std::uint64_t{s.swarm} + 1 : 1;
  const std::string why = checker::allocation_refusal(arrays * one, checker::mib_to_bytes(search.memory_limit_mb));
  if (why.empty()) return;
  const unsigned k = search.bitstate_log2_bits;
  if (s.swarm == 0)
    throw ConfigError(fmt::format(
        "--bits {}: the bit array of 2^{} bits needs {}; give a smaller --bits", k, k, why));
  throw ConfigError(fmt::format(
      "--bits {} --swarm {}: the bit arrays of 2^{} bits (one per worker, one for the coverage "
      "estimate) need {}; give a smaller --bits or --swarm",
      k, s.swarm, k, why));
}

/// The approximate store `s` names, into `c.search`: refused where it cannot answer.
void approximate(const RunSettings& s, RunConfig& c) {
  using checker::StoreKind;
  if (s.store != "exact" && s.store != "hash-compaction" && s.store != "bitstate")
    throw ConfigError(
        fmt::format("unknown store '{}' (expected exact|hash-compaction|bitstate)", s.store));
  if (s.swarm > 256) throw ConfigError("--swarm must be between 1 and 256 workers");
  if (s.swarm > 0 && (s.store == "hash-compaction" || (s.store == "exact" && s.store_named)))
    throw ConfigError("--swarm runs bitstate workers: it takes --store bitstate or no --store");
  const StoreKind store = s.swarm > 0 || s.store == "bitstate" ? StoreKind::Bitstate
                          : s.store == "hash-compaction"       ? StoreKind::HashCompaction
                                                               : StoreKind::Exact;
  if (store != StoreKind::Bitstate && s.bits != 0)
    throw ConfigError("--bits sizes the bitstate store: it takes --store bitstate or --swarm");
  if (s.bits != 0 && (s.bits < 10 || s.bits > 36))
    throw ConfigError("--bits must be between 10 and 36");
  if (store == StoreKind::Exact) return;
  const std::string mode = s.approximate_mode();
  const bool termination =
      std::any_of(c.selection.properties.begin(), c.selection.properties.end(),
                  [](const auto& p) { return p.expectation == checker::Expectation::Terminates; });
  if (termination && !c.selection.all)
    throw ConfigError(mode +
                      " cannot check termination: it needs the whole state graph, "
                      "which an approximate store does not keep");
  if (termination) {
    c.notes.push_back("termination needs the whole state graph: not checked by " + mode);
    c.selection.drop({"termination"});
  }
  if (s.swarm > 0 && s.time_limit == 0)
    throw ConfigError("--swarm runs until a violation or --time-limit: give --time-limit");
  c.search.store = store;
  c.search.order = checker::SearchOrder::Dfs;  // The stack is the path: no parents kept.
  if (s.bits != 0) c.search.bitstate_log2_bits = s.bits;
  c.search.swarm = s.swarm;
  c.search.seed = s.seed;
  if (store == StoreKind::Bitstate) check_bit_arrays(s, c.search);
  if (s.swarm == 0) {
    if (s.search == "bfs") c.notes.push_back(mode + " searches depth first");
    if (c.search.threads > 1 && s.threads > 1)
      c.notes.push_back(mode + " runs on one thread; --swarm W runs W workers");
    c.search.threads = 1;
  } else {
    c.search.threads = s.swarm;
  }
}

/// The reduction `s` asks for, into `c.search`, decided once: an explicit `por` the
/// model cannot keep sound is refused; by default, por wherever it is sound.
void reduction(const RunSettings& s, RunConfig& c) {
  std::uint32_t reads = 0;
  for (const auto& p : c.selection.properties) reads |= p.reads;
  const bool applies = model::ObjectSortingModel::reduction_applies(c.model, reads);
  if (s.reduce == checker::Reduction::Por && !applies) {
    if (c.model.semantics != model::Semantics::Async)
      throw ConfigError(
          "--reduce por applies to --semantics async only: under sync a state has one action "
          "but for ties and latency choices");
    if ((reads & ~model::reduction_safe_reads) != 0)
      throw ConfigError(fmt::format(
          "--reduce por does not preserve {} (timed claims read every step); use --reduce none",
          fmt::join(c.selection.groups, ",")));
    throw ConfigError(
        "--reduce por does not cover --monitors or the readings stale-help=expire|sub-fin, "
        "leave=when-accepted and nested-leave=forbidden (docs/reduction.md); use --reduce none");
  }
  c.search.reduce = s.reduce.value_or(checker::Reduction::Por) == checker::Reduction::Por && applies
                        ? checker::Reduction::Por
                        : checker::Reduction::None;
}

}  // namespace

unsigned thread_count(unsigned requested, const char* option) {
  if (requested > max_threads)
    throw ConfigError(fmt::format("{} must be between 0 (every core) and {}", option, max_threads));
  if (requested != 0) return requested;
  return std::clamp(std::thread::hardware_concurrency(), 1u, max_threads);
}

RunConfig configure(model::Scenario scenario, const RunSettings& s,
                    std::span<const model::StrategyTable> extra) {
  return configure(std::move(scenario), strategy_named(s.strategy, extra), s);
}

RunConfig configure(model::Scenario scenario, model::StrategyTable strategy, const RunSettings& s) {
  RunConfig c{.scenario = std::move(scenario), .strategy = std::move(strategy)};
  const model::Semantics semantics = semantics_named(s.semantics);
  if (s.latency < 1 || s.latency > 255) throw ConfigError("--latency must be between 1 and 255");
  if (semantics == model::Semantics::Async && s.latency != 1)
    throw ConfigError("--latency applies to --semantics sync only");
  if (s.inbox_capacity < 0 || s.inbox_capacity > 1'000'000)
    throw ConfigError("--inbox-capacity must be between 1 and 1000000");
  if (s.inbox_capacity > 0) c.scenario.inbox_capacity = s.inbox_capacity;

  try {
    c.selection = properties::select(s.properties, semantics);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  const model::Readings readings = readings_of(s, c.scenario.readings, c.strategy, c.notes);
  if (semantics == model::Semantics::Async && !c.selection.sync_only().empty()) {
    // Read off the sync clock: named, they are refused; under `all`, left out and said.
    if (!c.selection.all)
      throw ConfigError(fmt::format(
          "--property {}: read off the sync clock, these claims do not apply under async "
          "(docs/model.md \"Timed claims\"); theorem1 does, in each agent's own time, and "
          "fact1 in its happens-before form",
          fmt::join(c.selection.sync_only(), ", ")));
    c.notes.push_back(fmt::format("{} do not apply under async, not checked",
                                  fmt::join(c.selection.sync_only(), ", ")));
    c.selection.drop(c.selection.sync_only());
  }
  const bool fact1 = std::find(c.selection.groups.begin(), c.selection.groups.end(), "fact1") !=
                     c.selection.groups.end();
  if (semantics == model::Semantics::Async && fact1 &&
      c.scenario.objects.size() > model::max_happens_before_objects)
    throw ConfigError(fmt::format(
        "--property fact1 under async keeps one bit per object: at most {} objects (the "
        "scenario has {})",
        model::max_happens_before_objects, c.scenario.objects.size()));
  c.model = {.semantics = semantics,
             .latency = s.latency,
             .readings = readings,
             .monitors = s.monitors || c.selection.needs_monitors()};

  if (s.search != "bfs" && s.search != "dfs")
    throw ConfigError(fmt::format("unknown search '{}' (expected bfs|dfs)", s.search));
  if (s.time_limit < 0 || !(s.time_limit <= 1e9))  // Also NaN.
    throw ConfigError("--time-limit must be between 0 and 1e9 seconds");
  unsigned threads = thread_count(s.threads);
  if (threads > 1 && s.search == "dfs") {
    if (s.threads > 1)
      c.notes.push_back(
          fmt::format("--search dfs explores on one thread; --threads {} ignored", s.threads));
    threads = 1;
  }
  c.search = {.order = s.search == "dfs" ? checker::SearchOrder::Dfs : checker::SearchOrder::Bfs,
              .max_states = s.max_states,
              .time_limit_seconds = s.time_limit,
              .memory_limit_mb = s.memory_limit_mb,
              .threads = threads};
  approximate(s, c);
  reduction(s, c);
  if (!(s.race >= 0 && s.race <= 1e9))
    throw ConfigError("--race must be between 0 and 1e9 seconds");
  // The race runs beside the parallel exact BFS only (checker/explorer.hpp, explore).
  if (c.search.threads > 1 && c.search.order == checker::SearchOrder::Bfs &&
      c.search.store == checker::StoreKind::Exact)
    c.search.race_seconds = s.race;
  return c;
}

model::ObjectSortingModel RunConfig::build() const { return build(scenario); }

model::ObjectSortingModel RunConfig::build(model::Scenario other) const {
  return model::ObjectSortingModel(model::World(std::move(other)), strategy, model);
}

}  // namespace sortcheck::config
