#pragma once
/// Termination over an explored state graph (protocol.md §4): from every reachable state a
/// valid end is reachable (AG EF end), and no cycle runs through states that are not valid
/// ends (no livelock). A graph analysis after the search, outside the hot loop.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "checker/function_ref.hpp"
#include "checker/state_store.hpp"

namespace sortcheck::checker {

/// A transition of the explored graph: `to` follows `from` by its `action`-th successor.
struct Edge {
  StateId from = 0;
  StateId to = 0;
  std::uint32_t action = 0;
};

struct TerminationViolation {
  enum class Kind { NoWayToEnd, Livelock };
  Kind kind = Kind::NoWayToEnd;
  /// NoWayToEnd: the first such state (lowest id, so shallowest under BFS). Livelock: the
  /// cycle's first state.
  StateId state = no_state;
  /// NoWayToEnd: a witness that it never finishes, the actions from `state` to a state
  /// with no successor, or to the first state of `cycle`.
  std::vector<std::uint32_t> tail;
  /// The action indices around a cycle of unfinished states, from its first state back to
  /// it; empty if `tail` ends in a state without successors.
  std::vector<std::uint32_t> cycle;
};

/// An upper estimate of the memory the full analysis of `check_termination` takes on a
/// graph of this size (the Boost.Graph copy with its edge list and in/out lists, the
/// adjacency, the components and one search's marks).
[[nodiscard]] std::size_t termination_memory_bytes(std::size_t states, std::size_t edges);

/// An upper estimate of the memory of the first, light pass (a compressed sparse row copy
/// of the edges and a topological sort).
[[nodiscard]] std::size_t acyclic_check_memory_bytes(std::size_t states, std::size_t edges);

struct TerminationOutcome {
  bool out_of_memory = false;  ///< A pass would have passed the budget: no verdict.
  bool stopped = false;        ///< `stop` said so between or inside passes: no verdict.
  std::optional<TerminationViolation> violation;
};

/// Checks termination on the graph of `states` states with `edges` (no self-loops needed:
/// a state that only loops on itself simply has no edge) and valid ends `ends`, using at
/// most about `budget_bytes` of memory of its own. First a light pass: a graph without
/// cycles whose every state without successors is a valid end terminates. Only when that
/// fails does the full analysis run, to find the first state that cannot finish and build
/// its witness.
/// `stop`, if given, is asked between the passes and as the backward search goes: true
/// ends the analysis without a verdict (a time limit, an interrupt).
[[nodiscard]] TerminationOutcome check_termination(
    std::size_t states, std::span<const Edge> edges, std::span<const StateId> ends,
    std::size_t budget_bytes = SIZE_MAX, FunctionRef<bool()> stop = [] { return false; });

}  // namespace sortcheck::checker
