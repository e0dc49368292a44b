#pragma once
/// Explicit-state exploration of any `TransitionSystem`: breadth-first (the default; its
/// first counterexample is a shortest one) or depth-first. Both visit the same states.
///
/// Every `Always` property is evaluated on every stored state when it is first found;
/// every `AtTerminal` property on every state with no successor other than itself that is
/// not a valid end. The search stops at the first violation or at the first bound hit.

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "checker/bounds.hpp"
#include "checker/checkpoint.hpp"
#include "checker/frontier.hpp"
#include "checker/options.hpp"
#include "checker/process_memory.hpp"
#include "checker/property.hpp"
#include "checker/search_core.hpp"
#include "checker/search_store.hpp"
#include "checker/sequential_modules.hpp"
#include "checker/state_store.hpp"
#include "checker/termination.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

namespace detail {

using checker::Clock;

/// Prints "states, states/s, depth, frontier, memory" about once a second, as SPIN and TLC
/// do, and says when the search gives way to the termination analysis. On a terminal the
/// line is rewritten in place; elsewhere (a log, a pipe) each is a line of its own.
class Progress {
 public:
  Progress(std::FILE* out, Clock::time_point start, std::string label = {})
      : out_(out),
        start_(start),
        last_(start),
        prefix_(label.empty() ? "progress" : "progress [" + label + "]"),
        terminal_(out != nullptr && isatty(fileno(out)) != 0) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { end_line(); }

  void maybe_print(Clock::time_point now, std::uint64_t states, std::uint32_t depth,
                   std::size_t frontier) {
    if (out_ == nullptr || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - start_).count();
    if (terminal_) std::fputs("\r\033[K", out_);  // Back to the line's start, and clear it.
    std::fprintf(out_, "%s: %llu states, %.0f states/s, depth %u, frontier %zu, %.0f MB, %.0fs%s",
                 prefix_.c_str(), static_cast<unsigned long long>(states),
                 static_cast<double>(states) / secs, depth, frontier,
                 static_cast<double>(current_rss_bytes()) / 1e6, secs, terminal_ ? "" : "\n");
    pending_ = terminal_;
    std::fflush(out_);
  }

  /// The search is over; the graph analysis of `termination` starts (it prints nothing else).
  void termination(std::size_t states, std::size_t edges) {
    if (out_ == nullptr) return;
    end_line();
    const double secs = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(out_, "%s: search done at %.0fs; checking termination on %zu states, %zu edges\n",
                 prefix_.c_str(), secs, states, edges);
    std::fflush(out_);
  }

 private:
  /// Ends a line left open on a terminal, so that what is printed next starts on its own.
  void end_line() {
    if (!pending_) return;
    std::fputc('\n', out_);
    std::fflush(out_);
    pending_ = false;
  }

  std::FILE* out_;
  Clock::time_point start_, last_;
  std::string prefix_;
  bool terminal_;
  bool pending_ = false;
};

/// Why a state after `steps` steps is a termination counterexample.
[[nodiscard]] inline std::string fmt_no_way(std::size_t steps, bool cycles) {
  return "no run from the state after step " + std::to_string(steps) +
         " finishes the task: from there it " +
         (cycles ? "ends in a cycle of unfinished states"
                 : "ends where time passing changes nothing");
}

/// The memory the termination analysis may take: what is left under `--memory-limit`.
[[nodiscard]] inline std::size_t termination_budget(const CheckOptions& options) {
  if (options.memory_limit_mb == 0) return SIZE_MAX;
  const std::size_t limit = mib_to_bytes(options.memory_limit_mb), used = current_rss_bytes();
  return used < limit ? limit - used : 0;
}

/// Follows parents from `id` back to an initial state (in a `SearchStore` or a
/// `ConcurrentStateStore`).
template <class Store>
[[nodiscard]] std::vector<std::uint32_t> path_to(const Store& store, StateId id) {
  std::vector<std::uint32_t> path;
  for (;;) {
    const Parent p = store.parent(id);
    path.push_back(p.action);
    if (p.parent == no_state) break;
    id = p.parent;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

/// Fills `result` with termination's counterexample `v`, for the property named `name`.
template <class Store>
void report_termination(CheckResult& result, const Store& store, const TerminationViolation& v,
                        std::string_view name) {
  result.path = path_to(store, v.state);
  const std::size_t first_bad = result.path.size() - 1;
  result.path.insert(result.path.end(), v.tail.begin(), v.tail.end());
  if (!v.cycle.empty()) {
    result.cycle_start = result.path.size() - 1;
    result.path.insert(result.path.end(), v.cycle.begin(), v.cycle.end());
  }
  if (v.kind == TerminationViolation::Kind::Livelock)
    result.detail = "livelock: the cycle returns to an unfinished state forever";
  else
    result.detail = fmt_no_way(first_bad, !v.cycle.empty());
  result.property = name;
}

/// After a complete search: the termination analysis of the graph (`edges`, valid ends
/// `ends`) within what `--memory-limit` leaves. Returns `Incomplete` (the analysis would
/// pass the limit) or `Violated` (with the counterexample in `result`), or nothing when
/// termination holds.
template <class Store>
[[nodiscard]] std::optional<Verdict> judge_termination(CheckResult& result, const Store& store,
                                                       std::span<const Edge> edges,
                                                       std::span<const StateId> ends,
                                                       const CheckOptions& options,
                                                       Clock::time_point start, Progress& progress,
                                                       std::string_view name) {
  progress.termination(store.size(), edges.size());
  Bounds bounds(options, start);
  Bound bound = Bound::None;
  const auto outcome =
      check_termination(store.size(), edges, ends, termination_budget(options), [&] {
        bound = bounds.passed();
        return bound != Bound::None;
      });
  if (outcome.out_of_memory || outcome.stopped) {
    result.stop = outcome.stopped ? stop_of(bound) : Stop::MemoryLimit;
    return Verdict::Incomplete;
  }
  if (outcome.violation) {
    report_termination(result, store, *outcome.violation, name);
    return Verdict::Violated;
  }
  return std::nullopt;
}

/// The approximate searches (checker/approximate_explorer.hpp), for `options.store`.
template <StorableSystem M>
[[nodiscard]] CheckResult explore_approximate(const M& model,
                                              std::span<const Property<M>> properties,
                                              const CheckOptions& options);

/// The parallel BFS (checker/parallel_explorer.hpp), for `options.threads > 1`.
template <StorableSystem M>
[[nodiscard]] CheckResult explore_parallel(const M& model, std::span<const Property<M>> properties,
                                           const CheckOptions& options);

/// The parallel BFS raced by a depth-first worker (checker/race.hpp).
template <StorableSystem M>
[[nodiscard]] CheckResult explore_racing(const M& model, std::span<const Property<M>> properties,
                                         const CheckOptions& options);

}  // namespace detail

namespace detail {

/// The one-thread exact search, BFS or DFS, with checkpoints and the drawn graph.
template <StorableSystem M>
[[nodiscard]] CheckResult explore_sequential(const M& model,
                                             std::span<const Property<M>> properties,
                                             const CheckOptions& options) {
  using State = typename M::State;
  const auto start = detail::Clock::now();
  detail::Progress progress(options.progress, start, options.progress_label);
  CheckResult result;
  Bounds bounds(options, start);
  SearchStore<M> store(model);
  store.set_budget(&bounds.growth_budget());
  detail::Frontier frontier(options.order);
  std::vector<std::uint8_t> bytes, current_bytes;
  std::vector<std::pair<StateId, std::uint32_t>> arcs;  // A stubborn set's, until kept.
  State s;

  StateId first_end = no_state;  // The first valid end found: BFS's is a shortest run.
  const Judge<M> judge(model, properties);
  const Property<M>* const terminates = judge.terminates();
  const StateBound state_bound(options.max_states);
  // The state graph is recorded once, as one edge list, and only when a whole-graph
  // property or a drawing asks for it: the plain safety search keeps no edges.
  EdgeList edge_list(&bounds.growth_budget());
  std::vector<Edge>& edges = edge_list.edges();
  std::vector<StateId> ends;
  bool keep_edges = terminates != nullptr || options.graph != nullptr;
  const ReductionLayer<M> layer(model, options, judge.reads());
  const bool reduce = layer.active();
  // What the modules (checkpoints, the drawing; checker/sequential_modules.hpp) read.
  std::uint32_t expanding_depth = 0;
  StateId next_level_first = 0;
  SequentialSearch<M> modules_view{store, frontier,     first_end,       ends,
                                   edges, result.stats, expanding_depth, next_level_first};
  auto finish = [&](Verdict verdict) {
    if (options.graph != nullptr) draw_graph(*options.graph, modules_view);
    std::optional<std::vector<std::uint32_t>> end;
    if (first_end != no_state) end = detail::path_to(store, first_end);
    return finish_search(result, verdict, layer, std::move(end), figures_of(store), state_bound,
                         start);
  };
  auto violated = [&](const Property<M>& p, StateId id) {
    result.property = p.name;
    result.path = detail::path_to(store, id);
    return finish(Verdict::Violated);
  };
  // Returns true when a bound stops the search.
  auto over_max_states = [&] {
    if (!state_bound.passed(store.size())) return false;
    result.stop = stop_of(Bound::MaxStates);
    return true;
  };
  auto out_of_bounds = [&](std::uint32_t depth) {
    const auto now = detail::Clock::now();  // Every expansion: one can be slow at scale.
    progress.maybe_print(now, store.size(), depth, frontier.size());
    if (const Bound b = bounds.passed(now); b != Bound::None) result.stop = stop_of(b);
    return result.stop != Stop::None;
  };

  auto save = [&] { save_checkpoint(options, modules_view); };
  auto last_save = start;
  if (!options.resume.empty()) {
    restore_checkpoint(model, judge, options, keep_edges, reduce, modules_view);
  } else {
    std::vector<State> initial;
    model.init_states(initial);
    for (std::uint32_t i = 0; i < initial.size(); ++i) {
      store.encode(initial[i], bytes);
      const auto [id, fresh] = store.insert(bytes, Parent{no_state, i});
      if (!fresh) continue;
      if (over_max_states()) return finish(Verdict::Incomplete);
      if (model.is_valid_end(initial[i])) {
        if (first_end == no_state) first_end = id;
        if (terminates != nullptr) ends.push_back(id);
      }
      if (const auto* p = judge.first_failing(initial[i], Expectation::Always))
        return violated(*p, id);
      frontier.push(id, 0);
    }
    next_level_first = static_cast<StateId>(store.size());
  }

  while (!frontier.empty()) {
    // Bounds and checkpoints between two expansions, where the search can go on from.
    if (out_of_bounds(expanding_depth)) {
      if (!options.checkpoint.empty()) save();
      return finish(Verdict::Incomplete);
    }
    if (!options.checkpoint.empty() &&
        std::chrono::duration<double>(detail::Clock::now() - last_save).count() >=
            options.checkpoint_seconds) {
      save();
      last_save = detail::Clock::now();
    }
    // Variables, not structured bindings: the lambdas below capture them (clang before 16
    // rejects captured bindings).
    const auto entry = frontier.pop();
    const StateId id = entry.first;
    const std::uint32_t depth = entry.second;
    if (depth != expanding_depth) {  // BFS: a new level; its successors get ids from here.
      expanding_depth = depth;
      next_level_first = static_cast<StateId>(store.size());
    }
    result.stats.depth = std::max(result.stats.depth, depth);
    try {
      store.read_state(id, current_bytes, s);  // The store's own bytes: decoded unchecked.
      bool terminal = true;
      const Property<M>* failed = nullptr;
      StateId failed_id = no_state;
      // One successor, reached by the action with code `code`. Returns its id and freshness.
      auto visit = [&](const State& next, std::uint32_t code) -> std::pair<StateId, bool> {
        ++result.stats.transitions;
        store.encode(next, bytes);
        if (is_self_loop(bytes, current_bytes)) return {id, false};
        terminal = false;
        const auto [next_id, fresh] = store.insert(bytes, Parent{id, code});
        if (!fresh || over_max_states()) return {next_id, fresh};
        if (model.is_valid_end(next)) {
          if (first_end == no_state) first_end = next_id;
          if (terminates != nullptr) ends.push_back(next_id);
        }
        if ((failed = judge.first_failing(next, Expectation::Always)) != nullptr) {
          failed_id = next_id;
          return {next_id, fresh};
        }
        frontier.push(next_id, depth + 1);
        return {next_id, fresh};
      };
      auto stopped = [&] { return failed != nullptr || result.stop != Stop::None; };
      auto record = [&](StateId from, StateId to, std::uint32_t code) {
        if (to == from || !keep_edges) return;
        // A drawing past its size is not drawn: unless termination needs them, edges go.
        if (terminates == nullptr && options.graph->max_states != 0 &&
            store.size() > options.graph->max_states) {
          keep_edges = false;
          edges = {};
          return;
        }
        if (!edge_list.add({from, to, code})) result.stop = stop_of(Bound::MemoryLimit);
      };
      ++result.stats.expanded;
      const bool kept = layer.expand(
          s, id, terminal, arcs, visit,
          [&](StateId to, std::uint32_t code) { record(id, to, code); }, stopped,
          [&](StateId to) { return options.order == SearchOrder::Bfs && to >= next_level_first; });
      if (kept) ++result.stats.reduced_expanded;
      if (failed != nullptr) {
        result.stats.depth = std::max(result.stats.depth, depth + 1);
        return violated(*failed, failed_id);
      }
      if (result.stop != Stop::None) return finish(Verdict::Incomplete);
      if (terminal)
        if (const auto* p = judge.failing_at_terminal(s)) return violated(*p, id);
    } catch (...) {  // The model failed on state `id`: the trace leads to it.
      record_exception(result);
      if (result.stop == Stop::InternalError) result.path = detail::path_to(store, id);
      return finish(Verdict::Incomplete);
    }
  }
  if (terminates != nullptr) {
    if (const auto verdict = detail::judge_termination(result, store, edges, ends, options, start,
                                                       progress, terminates->name))
      return finish(*verdict);
  }
  return finish(Verdict::Holds);
}

}  // namespace detail

/// Explores the reachable states of `model`, checking `properties`. An exception the model
/// raises inside the search ends it `Incomplete` (record_exception()), never as a verdict;
/// only a checkpoint that cannot be read or written (CheckpointError) is thrown on.
template <StorableSystem M>
[[nodiscard("inspect the verdict")]] CheckResult explore(const M& model,
                                                         std::span<const Property<M>> properties,
                                                         const CheckOptions& options = {}) {
  try {
    if (options.store != StoreKind::Exact)
      return detail::explore_approximate(model, properties, options);
    if (options.threads > 1 && options.order == SearchOrder::Bfs && options.graph == nullptr &&
        options.checkpoint.empty() && options.resume.empty())
      return options.race_seconds > 0 ? detail::explore_racing(model, properties, options)
                                      : detail::explore_parallel(model, properties, options);
    return detail::explore_sequential(model, properties, options);
  } catch (const CheckpointError&) {
    throw;
  } catch (...) {  // No state known: the searches record the one they were expanding.
    CheckResult result;
    record_exception(result);
    if (options.store != StoreKind::Exact)
      result.approximation = Approximation{.store = options.store};
    return result;
  }
}

}  // namespace sortcheck::checker

#include "checker/approximate_explorer.hpp"
#include "checker/parallel_explorer.hpp"
#include "checker/race.hpp"
