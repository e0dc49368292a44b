#pragma once
/// Counterexample traces: the readable log of cli.md and the JSON that `replay` reads.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "checker/function_ref.hpp"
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

/// json_trace of the run from `initial` by `actions`, re-executed step by step as it is
/// written, so that only one step is held (a simulated run may take a million): its text
/// goes to `sink` in pieces, a step at a time, until `sink` returns false (a size cap). True
/// if all of it went. Throws std::logic_error if an action is not enabled where it is taken.
[[nodiscard]] bool stream_json_trace(const Model& m, model::WorldState initial,
                                     std::span<const model::Action> actions,
                                     const TraceHeader& header, std::uint32_t initial_index,
                                     bool full, checker::FunctionRef<bool(std::string_view)> sink);

/// Messages sent along the run, by kind.
[[nodiscard]] model::MessageTally count_messages(const RecordedRun& run);

/// "help 2, will-help 2, ..." with every kind, zeros included, so runs compare line by line.
[[nodiscard]] std::string messages_text(const model::MessageTally& counts);

/// Every variant's value, as a JSON object (the summary's and the trace's `readings`).
[[nodiscard]] nlohmann::json readings_json(const model::Readings& r);

/// For a state in the paper's deadlock configuration: whether it is permanent (stuck) or
/// transient, and then each action that still moves it on, with the rule behind it.
[[nodiscard]] std::string deadlock_persistence(const Model& m, const model::WorldState& s);

/// One step of the readable trace, as its block prints it: per agent that acted, its module,
/// its state change in the paper's spelling, where it is, the messages it received and sent
/// and the notes of the rules that decided (`select-help: r1, nearest (d=2)`).
[[nodiscard]] std::string step_text(const model::WorldState& before,
                                    const model::WorldState& after, const model::StepLog& log);

/// The decisions of one step, each with its agent: "r2 select-help: r1, highest priority".
[[nodiscard]] std::vector<std::string> decision_notes(const model::StepLog& log);

/// A state as data, as the JSON trace has it: every agent (`id`, `phase`, `cell`, `object`),
/// every object (`id`, `status`, `cell`, `needs`), `in_flight`, `queued` and `wait_for`
/// (wait_for_edges: `agent`, `on`, `object`, `why`).
[[nodiscard]] nlohmann::json state_json(const Model& m, const model::WorldState& s);

/// What does not change from state to state: the area, the subareas (`[x0, y0, x1, y1]`, in
/// agent order) and each object's `id`, `at`, `to` (its destination) and `needs` (n_i).
[[nodiscard]] nlohmann::json scenario_json(const Model& m);

/// An action path as the readable trace prints it (`action path: 0/0/1`): the initial
/// state's index, then the index of each action among the state's enabled ones.
[[nodiscard]] std::string action_path_text(std::span<const std::uint32_t> indices);
/// Parses "0/0/1" (an empty text is "0", the first initial state). Throws
/// std::invalid_argument naming what is wrong; whether the indices exist is the model's to
/// say (checker::replay_indices).
[[nodiscard]] std::vector<std::uint32_t> parse_action_path(std::string_view text);

/// A JSON trace that cannot be read as one (replay: exit 2).
struct MalformedTrace : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// `j[key]`, which must be of `type` (an unsigned number passes as an integer); `where`
/// names the place in messages. Throws MalformedTrace.
[[nodiscard]] const nlohmann::json& trace_field(const nlohmann::json& j, const char* key,
                                                nlohmann::json::value_t type,
                                                const std::string& where);
/// `j[key]` as an integer in 0..65535. Throws MalformedTrace.
[[nodiscard]] std::uint16_t trace_small(const nlohmann::json& j, const char* key,
                                        const std::string& where);
/// A step's `action` of a JSON trace. Throws MalformedTrace.
[[nodiscard]] model::Action trace_action(const nlohmann::json& j, const std::string& where);

/// The wait-for summary of a state: each waiting agent, its object, the group it has and
/// needs, and the queued messages it cannot act on.
[[nodiscard]] std::string wait_for_summary(const Model& m, const model::WorldState& s);

/// One edge of who waits for whom; the §4 deadlock (Lin & Hsu §4) is a cycle of them. A
/// finder waiting at its object waits for every waiting agent that holds its help unanswered;
/// a helper waiting in a group waits for the group's finder.
struct WaitEdge {
  model::AgentId waiter = 0, on = 0;
  model::ObjectId object = 0;
  bool holds_help = false;  ///< `on` holds help(object); otherwise `waiter` is in `on`'s group.
};
[[nodiscard]] std::vector<WaitEdge> wait_for_edges(const Model& m, const model::WorldState& s);

}  // namespace sortcheck::cli
