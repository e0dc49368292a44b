#pragma once
/// Options and results of one exploration.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace sortcheck::checker {

enum class SearchOrder { Bfs, Dfs };

/// An explored state graph (CheckOptions::graph).
struct Graph {
  std::vector<std::vector<std::uint8_t>> states;  ///< Encoded, by state id.
  struct Arc {
    std::uint32_t from = 0, to = 0;
  };
  std::vector<Arc> arcs;
  /// Draw nothing (leave `states` and `arcs` empty) above this many states; 0: no bound.
  std::size_t max_states = 0;
  std::size_t total_states = 0;  ///< States explored, drawn or not.
};

/// Bounds of zero mean "no bound". Hitting any bound yields `Verdict::Incomplete`.
struct CheckOptions {
  SearchOrder order = SearchOrder::Bfs;
  /// States explored: the search stops, incomplete, rather than store one more.
  std::uint64_t max_states = 0;
  double time_limit_seconds = 0;
  /// Where the time limit counts from; unset, the search's own start. `check` passes the
  /// process's start, so that loading and output count too.
  std::optional<std::chrono::steady_clock::time_point> time_origin;
  std::uint64_t memory_limit_mb = 0;  ///< The process's resident set.
  /// Where the progress line goes, about once a second; null for none.
  std::FILE* progress = nullptr;
  /// If set, receives the explored graph: every state's encoding (by id) and every edge
  /// other than self-loops. For drawing small spaces; it costs memory per state.
  Graph* graph = nullptr;
  /// Partial-order reduction, for a model that offers it (HasReduction) and properties it
  /// can keep (`reduction_applies`); otherwise ignored, and `Stats::reduced` stays false.
  bool reduce = false;
  /// One-thread searches only (checker/checkpoint.hpp): save the search to `checkpoint`
  /// every `checkpoint_seconds` and when a time, memory or interrupt bound stops it; go on
  /// from `resume` instead of from the initial states. `fingerprint` says what is searched
  /// (the caller's text): a checkpoint of another fingerprint is refused.
  std::string checkpoint;
  double checkpoint_seconds = 60;
  std::string resume;
  std::string fingerprint;
  /// Worker threads. 0 or 1: the sequential search. More: the level-synchronous parallel
  /// BFS (checker/parallel_explorer.hpp), with the same verdict and, on a complete search,
  /// the same state count. DFS and `graph` always run on one thread.
  unsigned threads = 0;
};

enum class Verdict { Holds, Violated, Incomplete };

[[nodiscard]] constexpr const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Holds: return "holds";
    case Verdict::Violated: return "violated";
    case Verdict::Incomplete: return "incomplete";
  }
  return "?";
}

struct Stats {
  std::uint64_t states = 0;       ///< Distinct states stored.
  std::uint64_t transitions = 0;  ///< (state, action) pairs evaluated, self-loops included.
  std::uint32_t depth = 0;        ///< Deepest state reached (initial states have depth 0).
  double seconds = 0;
  std::uint64_t store_bytes = 0;       ///< Memory held by the visited store.
  std::uint64_t payload_bytes = 0;     ///< Encoded state bytes alone.
  double peak_memory_mb = 0;           ///< Peak resident set of the process.
  bool reduced = false;                ///< Partial-order reduction ran.
  std::uint64_t expanded = 0;          ///< States whose successors were computed.
  std::uint64_t reduced_expanded = 0;  ///< Of those, expanded by a stubborn set alone.
  unsigned threads = 1;                ///< Worker threads the search ran on.
  [[nodiscard]] double states_per_second() const {
    return seconds > 0 ? static_cast<double>(states) / seconds : 0;
  }
};

/// The outcome of one exploration. On a violation, `path` holds the index of the initial
/// state and then one action index per step to the violating state.
struct CheckResult {
  Verdict verdict = Verdict::Holds;
  std::string property;           ///< The violated property's name, if any.
  std::string incomplete_reason;  ///< Which bound stopped the search.
  std::vector<std::uint32_t> path;
  /// The path, in the same form, to the first valid end found (with BFS a shortest run
  /// that finishes); empty if none was found.
  std::vector<std::uint32_t> end_path;
  /// For a livelock: `path` ends with a cycle, whose first state is the one reached after
  /// `cycle_start` actions. Empty otherwise.
  std::optional<std::size_t> cycle_start;
  std::string detail;  ///< A sentence on how a whole-graph property failed, if one did.
  Stats stats;
};

}  // namespace sortcheck::checker
