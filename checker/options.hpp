#pragma once
/// Options and results of one exploration.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sortcheck::checker {

enum class SearchOrder { Bfs, Dfs };

[[nodiscard]] constexpr const char* order_name(SearchOrder o) {
  return o == SearchOrder::Dfs ? "dfs" : "bfs";
}

/// The visited set. `Exact` keeps every state; the others keep a hash of each and may miss
/// states (checker/approximate_store.hpp): their searches never report `Holds`.
enum class StoreKind { Exact, HashCompaction, Bitstate };

[[nodiscard]] constexpr const char* store_name(StoreKind k) {
  switch (k) {
    case StoreKind::Exact: return "exact";
    case StoreKind::HashCompaction: return "hash-compaction";
    case StoreKind::Bitstate: return "bitstate";
  }
  return "?";
}

/// The reduction a search runs (docs/reduction.md): none, or partial-order reduction by
/// stubborn sets with the cycle proviso. config::configure() decides it once for every
/// command and the C++ API.
enum class Reduction { None, Por };

[[nodiscard]] constexpr const char* reduction_name(Reduction r) {
  return r == Reduction::Por ? "por" : "none";
}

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
  /// Names the run on the progress line ("progress [priority]: ..."), e.g. the strategy set
  /// of `--strategy all`; empty for none.
  std::string progress_label;
  /// If set, receives the explored graph: every state's encoding (by id) and every edge
  /// other than self-loops. For drawing small spaces; it costs memory per state.
  Graph* graph = nullptr;
  /// Partial-order reduction, for a model that offers it (HasReduction) and properties it
  /// can keep (`reduction_applies`); otherwise ignored, and `Stats::reduced` stays false
  /// (checker/search_core.hpp, ReductionLayer).
  Reduction reduce = Reduction::None;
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
  /// An approximate store searches depth first on one thread (checker/approximate_explorer.hpp).
  StoreKind store = StoreKind::Exact;
  unsigned bitstate_log2_bits = 30;  ///< Bitstate: 2^K bits (128 MiB at 30).
  /// Swarm: this many bitstate workers, each a depth-first search with its own seed (hash
  /// and successor order), run again with new seeds until a violation or a bound.
  unsigned swarm = 0;
  std::uint64_t seed = 1;  ///< The approximate searches' seed.
  /// The counterexample race (checker/race.hpp): with `threads` > 1, a breadth-first exact
  /// search, a depth-first bitstate worker searches beside it for the first `race_seconds`
  /// (0: no race). A counterexample it finds first is reported, marked as not the shortest,
  /// unless the breadth-first search finds one during the grace that follows.
  double race_seconds = 0;
  /// Set by the caller to stop the search (Stop::Cancelled): the race, once its grace has
  /// passed. Null: never.
  const std::atomic<bool>* cancel = nullptr;
  /// Threads lent away for now (to the race's worker): the parallel search starts `threads`
  /// minus this many workers at each level. Null: none.
  const std::atomic<unsigned>* lent_threads = nullptr;
  /// Tests of the race: its worker's first run ends before the breadth-first search starts,
  /// with no grace, so that every counterexample the worker finds is the one reported.
  bool race_worker_first = false;
};

enum class Verdict { Holds, Violated, Incomplete };

/// Why a search ended before a verdict (CheckResult::stop): a bound (checker/bounds.hpp's
/// Bound, by the same names), or one of the ends only some searches have.
enum class Stop {
  None,
  MaxStates,
  TimeLimit,
  MemoryLimit,
  Interrupted,
  /// An approximate search ran out of states to search: it never says holds.
  Approximate,
  /// A swarm worker's run, ended by another worker's violation or bound.
  Stopped,
  /// An exception inside the search (the model's, a strategy's, the reduction's): a defect
  /// of sortcheck, never the user's bad input and never a verdict. The message is `detail`.
  InternalError,
  /// std::bad_alloc inside the search: the machine's memory ran out (`--memory-limit`, when
  /// given, is MemoryLimit).
  OutOfMemory,
  /// Its caller stopped it (CheckOptions::cancel): the race's worker had a counterexample.
  Cancelled,
};

/// As the summary's `bound:` names it ("" for None).
[[nodiscard]] constexpr const char* stop_name(Stop s) {
  switch (s) {
    case Stop::None: return "";
    case Stop::MaxStates: return "max-states";
    case Stop::TimeLimit: return "time-limit";
    case Stop::MemoryLimit: return "memory-limit";
    case Stop::Interrupted: return "interrupted";
    case Stop::Approximate: return "approximate";
    case Stop::Stopped: return "stopped";
    case Stop::InternalError: return "internal-error";
    case Stop::OutOfMemory: return "memory";
    case Stop::Cancelled: return "cancelled";
  }
  return "";
}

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

/// Which search of a race found the counterexample reported (CheckResult::race).
enum class Finder { Bfs, Dfs };

[[nodiscard]] constexpr const char* finder_name(Finder f) {
  return f == Finder::Dfs ? "dfs" : "bfs";
}

/// What the counterexample race did (checker/race.hpp).
struct Race {
  double seconds = 0;               ///< How long its depth-first worker ran.
  std::uint64_t worker_states = 0;  ///< States the worker took for new, its runs summed.
  std::uint64_t worker_runs = 0;    ///< Depth-first runs it started.
  /// Seconds from the search's start to the worker's first counterexample, and its steps.
  std::optional<double> first_found_seconds;
  std::size_t first_steps = 0;
  std::size_t steps = 0;  ///< The worker's reported counterexample, after shortening.
  /// The search whose counterexample `path` is: a breadth-first one is a shortest, a
  /// depth-first one need not be. Unset: no violation was found.
  std::optional<Finder> found_by;
  std::uint32_t bfs_depth = 0;  ///< The breadth-first search's depth when it stopped.
};

/// What an approximate search may have missed (CheckResult::approximation).
struct Approximation {
  StoreKind store = StoreKind::HashCompaction;
  unsigned log2_bits = 0;   ///< Bitstate: the bit array's size, 2^K bits.
  unsigned hash_count = 0;  ///< Bitstate: bits set per state.
  double fill = 0;          ///< Bitstate: the fraction of bits set (of the last worker's).
  /// Expected states missed: for hash compaction an upper bound, n(n-1)/2^65; for bitstate
  /// an estimate from the fill at each insertion. Summed over a swarm's runs.
  double expected_omitted = 0;
  /// The probability that any state was missed, at most `expected_omitted` (capped at 1).
  [[nodiscard]] double omission_probability() const {
    return expected_omitted < 1 ? expected_omitted : 1;
  }
  unsigned swarm = 0;            ///< Workers, for a swarm; 0 otherwise.
  std::uint64_t swarm_runs = 0;  ///< Searches the workers started.
  double covered_states = 0;     ///< A swarm: distinct states its runs covered (estimate).
};

/// The outcome of one exploration. On a violation, `path` holds the index of the initial
/// state and then one action index per step to the violating state; on an internal error,
/// to the state whose expansion raised it (empty if no state was being expanded).
struct CheckResult {
  Verdict verdict = Verdict::Holds;
  std::string property;           ///< The violated property's name, if any.
  Stop stop = Stop::None;         ///< Why the search stopped before a verdict, if it did.
  std::vector<std::uint32_t> path;
  /// The path, in the same form, to the first valid end found (with BFS a shortest run
  /// that finishes); empty if none was found.
  std::vector<std::uint32_t> end_path;
  /// For a livelock: `path` ends with a cycle, whose first state is the one reached after
  /// `cycle_start` actions. Empty otherwise.
  std::optional<std::size_t> cycle_start;
  /// A sentence on how a whole-graph property failed, if one did; for an internal error,
  /// the exception's message.
  std::string detail;
  Stats stats;
  /// Set by an approximate search, whose verdict is then never `Holds`.
  std::optional<Approximation> approximation;
  /// Set when the counterexample race ran (CheckOptions::race_seconds).
  std::optional<Race> race;
};

/// Ends `result` on an exception recorded as `stop` (InternalError or OutOfMemory) and
/// `detail` (here, or by another rank of the distributed search).
inline void record_exception_text(CheckResult& result, Stop stop, std::string detail) {
  result.verdict = Verdict::Incomplete;
  result.property.clear();
  result.path.clear();
  result.stop = stop;
  result.detail = std::move(detail);
}

/// Ends `result` on the exception being handled: call it from a catch block. The caller
/// sets `path` (to the state being expanded) if it knows one.
inline void record_exception(CheckResult& result) {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    record_exception_text(result, Stop::OutOfMemory,
                          "out of memory (std::bad_alloc) during the search");
  } catch (const std::exception& e) {
    record_exception_text(result, Stop::InternalError, e.what());
  } catch (...) {
    record_exception_text(result, Stop::InternalError, "an exception of unknown type");
  }
}

/// Whether `result` ended on an exception (record_exception()).
[[nodiscard]] inline bool ended_on_exception(const CheckResult& result) {
  return result.stop == Stop::InternalError || result.stop == Stop::OutOfMemory;
}

}  // namespace sortcheck::checker
