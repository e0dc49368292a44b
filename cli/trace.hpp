#pragma once
/// Counterexample traces: the readable log of cli.md and the JSON that `replay` reads.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "checker/path.hpp"
#include "model/object_sorting_model.hpp"

namespace sortcheck::cli {

using Model = model::ObjectSortingModel;
using Path = checker::Path<Model>;

/// What a trace is a trace of.
struct TraceHeader {
  std::string scenario_file;
  std::string scenario_text;  ///< The TOML itself, so a JSON trace replays on its own.
  std::string property;       ///< The violated property's name ("" if none).
  std::string property_cite;
  std::string search;  ///< "bfs", "dfs", or "race" (the race's depth-first worker: no shortest).
  std::optional<std::size_t> cycle_start;  ///< Livelock: the cycle starts after this many steps.
  std::string detail;                      ///< How a whole-graph property failed.
  /// Set: the run leads to the state whose expansion raised this exception (an internal
  /// error); it names no property and finishes no task.
  std::string internal_error;
  /// `replay --strategy`: in place of "counterexample to P" and of "P violated" after the
  /// final state, what the replayed schedule shows under the other set.
  std::string heading;
  std::string final_verdict;
};

/// A run as every output reads it, executed once: its path and, per step, what happened in
/// it (who acted, in which module, the states entered, messages in and out, decisions).
struct RecordedRun {
  Path path;
  std::vector<model::StepLog> logs;  ///< logs[i] is step i + 1's.
};

/// Re-executes `path` once with logs.
[[nodiscard]] RecordedRun record(const Model& m, Path path);
/// The same, unless `stop`, asked before each step, says stop.
[[nodiscard]] std::optional<RecordedRun> record(const Model& m, Path path,
                                                checker::FunctionRef<bool()> stop);

/// The readable trace: the initial state in full, one block per step in the paper's
/// vocabulary, then the final state, the failing property and, for a deadlock, the
/// wait-for summary.
[[nodiscard]] std::string readable_trace(const Model& m, const RecordedRun& run,
                                         const TraceHeader& header);

/// The JSON trace format's version. 2: states encoded in one part per agent
/// (model/state_codec.hpp); version 1 traces no longer replay.
inline constexpr int trace_version = 2;

/// The JSON trace (docs/schemas/trace.schema.json): header, scenario text, and per step the
/// action, who acted, the messages sent and received, the decisions, the state as data and
/// its encoding (hex), which `replay` checks. `full = false` leaves each step's agents and
/// objects out (the initial state keeps them): for long runs of many agents.
[[nodiscard]] nlohmann::json json_trace(const Model& m, const RecordedRun& run,
                                        const TraceHeader& header, std::uint32_t initial_index,
                                        bool full = true);

/// Messages sent along the run, by kind.
[[nodiscard]] model::MessageTally count_messages(const RecordedRun& run);

/// "help 2, will-help 2, ..." with every kind, zeros included, so runs compare line by line.
[[nodiscard]] std::string messages_text(const model::MessageTally& counts);

/// Every variant's value, as a JSON object (the summary's and the trace's `readings`).
[[nodiscard]] nlohmann::json readings_json(const model::Readings& r);

/// For a state in the paper's deadlock configuration: whether it is permanent (stuck) or
/// transient, and then each action that still moves it on, with the rule behind it.
[[nodiscard]] std::string deadlock_persistence(const Model& m, const model::WorldState& s);

/// The wait-for summary of a state: each waiting agent, its object, the group it has and
/// needs, and the queued messages it cannot act on.
[[nodiscard]] std::string wait_for_summary(const Model& m, const model::WorldState& s);

}  // namespace sortcheck::cli
