#pragma once
/// Explicit-state exploration of any `TransitionSystem`: breadth-first (the default; its
/// first counterexample is a shortest one) or depth-first. Both visit the same states.
///
/// Every `Always` property is evaluated on every stored state when it is first found;
/// every `AtTerminal` property on every state with no successor other than itself that is
/// not a valid end. The search stops at the first violation or at the first bound hit.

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
#include "checker/options.hpp"
#include "checker/process_memory.hpp"
#include "checker/property.hpp"
#include "checker/search_core.hpp"
#include "checker/search_store.hpp"
#include "checker/state_store.hpp"
#include "checker/termination.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

namespace detail {

using checker::Clock;

/// Prints "states, states/s, depth, frontier, memory" about once a second, as SPIN and TLC
/// do, and says when the search gives way to the termination analysis.
class Progress {
 public:
  Progress(std::FILE* out, Clock::time_point start) : out_(out), start_(start), last_(start) {}

  void maybe_print(Clock::time_point now, std::uint64_t states, std::uint32_t depth,
                   std::size_t frontier) {
    if (out_ == nullptr || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - start_).count();
    std::fprintf(out_,
                 "progress: %llu states, %.0f states/s, depth %u, frontier %zu, %.0f MB, %.0fs\n",
                 static_cast<unsigned long long>(states), static_cast<double>(states) / secs, depth,
                 frontier, static_cast<double>(current_rss_bytes()) / 1e6, secs);
    std::fflush(out_);
  }

  /// The search is over; the graph analysis of `termination` starts (it prints nothing else).
  void termination(std::size_t states, std::size_t edges) const {
    if (out_ == nullptr) return;
    const double secs = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(out_,
                 "progress: search done at %.0fs; checking termination on %zu states, %zu edges\n",
                 secs, states, edges);
    std::fflush(out_);
  }

 private:
  std::FILE* out_;
  Clock::time_point start_, last_;
};

/// The frontier. DFS keeps a stack of (id, depth). BFS needs no storage: the store hands
/// out ids in discovery order, so the FIFO is the id range [head, pushed), and depths are
/// kept as the first id of each level.
class Frontier {
 public:
  explicit Frontier(SearchOrder order) : order_(order) {}
  void push(StateId id, std::uint32_t depth) {
    if (order_ == SearchOrder::Dfs) {
      stack_.push_back({id, depth});
      return;
    }
    assert(id == pushed_ && "BFS pushes every new id, in order");
    if (levels_.empty() || levels_.back().second != depth) levels_.push_back({id, depth});
    ++pushed_;
  }
  [[nodiscard]] bool empty() const { return size() == 0; }
  [[nodiscard]] std::size_t size() const {
    return order_ == SearchOrder::Dfs ? stack_.size() : pushed_ - head_;
  }
  /// The frontier as a checkpoint keeps it.
  void save(CheckpointWriter& w) const {
    w.number(head_);
    w.number(pushed_);
    w.number(level_);
    for (const auto* list : {&levels_, &stack_}) {
      w.number(list->size());
      for (const auto& [id, depth] : *list) {
        w.number(id);
        w.number(depth);
      }
    }
  }
  /// What a restored frontier implies for the rest of the checkpoint.
  struct Restored {
    std::vector<bool> expanded;   ///< By id: popped, so expanded, before the checkpoint.
    std::uint32_t max_depth = 0;  ///< The deepest expanded state's depth (0 if none).
    /// BFS: the depth being expanded and the first id of the level after it.
    std::optional<std::pair<std::uint32_t, StateId>> level;
  };
  /// Restores what save() wrote for a store whose state v is `depths[v]` actions from an
  /// initial state, checking it against them (r.fail() otherwise): a checkpoint is written
  /// between two expansions with every stored state pushed and the frontier not empty.
  /// BFS: ids [head, pushed) with pushed the store's size, levels from {0, 0} on, one depth
  /// more each, each id at its level's depth, `level_` the level of id head - 1. DFS: a stack
  /// of distinct ids at their depths.
  Restored restore(CheckpointReader& r, std::span<const std::uint32_t> depths) {
    const std::uint64_t n = depths.size();
    head_ = static_cast<StateId>(r.number_below(n + 1, "the frontier's head"));
    pushed_ = static_cast<StateId>(r.number_below(n + 1, "the frontier's end"));
    level_ = r.number_below(n + 1, "the frontier's level");
    for (auto* list : {&levels_, &stack_}) {
      list->resize(r.count_below(n + 1, 2, "the frontier's length"));
      for (auto& [id, depth] : *list) {
        id = static_cast<StateId>(r.number_below(n, "a frontier state"));
        depth = static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32, "a depth"));
        if (depth != depths[id]) r.fail("a frontier depth differs from its state's");
      }
    }
    Restored out{.expanded = std::vector<bool>(n, order_ == SearchOrder::Dfs)};
    if (order_ == SearchOrder::Dfs) {
      if (head_ != 0 || pushed_ != 0 || level_ != 0 || !levels_.empty())
        r.fail("a breadth-first frontier in a depth-first search");
      if (stack_.empty()) r.fail("an empty frontier");
      for (const auto& [id, depth] : stack_) {
        if (!out.expanded[id]) r.fail("a state twice on the frontier");
        out.expanded[id] = false;
      }
    } else {
      if (!stack_.empty()) r.fail("a depth-first frontier in a breadth-first search");
      if (pushed_ != n) r.fail("the frontier's end is not the number of states");
      if (head_ >= pushed_) r.fail("an empty frontier");
      if (levels_.empty() || levels_.front() != std::pair<StateId, std::uint32_t>{0, 0})
        r.fail("the first level is not the initial states'");
      for (std::size_t l = 1; l < levels_.size(); ++l)
        if (levels_[l].first <= levels_[l - 1].first ||
            levels_[l].second != levels_[l - 1].second + 1)
          r.fail("levels out of order");
      for (std::size_t l = 0; l < levels_.size(); ++l) {
        const StateId last = l + 1 < levels_.size() ? levels_[l + 1].first : pushed_;
        for (StateId v = levels_[l].first; v < last; ++v)
          if (depths[v] != levels_[l].second) r.fail("a state outside its level");
      }
      std::size_t level = 0;
      if (head_ > 0)
        while (level + 1 < levels_.size() && levels_[level + 1].first <= head_ - 1) ++level;
      if (level_ != level) r.fail("the frontier's level is not its head's");
      for (StateId v = 0; v < head_; ++v) out.expanded[v] = true;
      out.level = {levels_[level].second,
                   level + 1 < levels_.size() ? levels_[level + 1].first : pushed_};
    }
    for (StateId v = 0; v < n; ++v)
      if (out.expanded[v]) out.max_depth = std::max(out.max_depth, depths[v]);
    return out;
  }
  std::pair<StateId, std::uint32_t> pop() {
    if (order_ == SearchOrder::Dfs) {
      auto top = stack_.back();
      stack_.pop_back();
      return top;
    }
    const StateId id = head_++;
    while (level_ + 1 < levels_.size() && levels_[level_ + 1].first <= id) ++level_;
    return {id, levels_[level_].second};
  }

 private:
  SearchOrder order_;
  std::vector<std::pair<StateId, std::uint32_t>> stack_, levels_;
  StateId head_ = 0, pushed_ = 0;
  std::size_t level_ = 0;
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
[[nodiscard]] std::optional<Verdict> judge_termination(
    CheckResult& result, const Store& store, std::span<const Edge> edges,
    std::span<const StateId> ends, const CheckOptions& options, Clock::time_point start,
    const Progress& progress, std::string_view name) {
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
  detail::Progress progress(options.progress, start);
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
  auto finish = [&](Verdict verdict) {
    if (options.graph != nullptr) {  // The drawing: the store's states and the edge list.
      options.graph->total_states = store.size();
      if (options.graph->max_states == 0 || store.size() <= options.graph->max_states) {
        for (StateId v = 0; v < store.size(); ++v)
          store.read(v, options.graph->states.emplace_back());
        for (const Edge& e : edges) options.graph->arcs.push_back({e.from, e.to});
      }
    }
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

  std::uint32_t expanding_depth = 0;
  StateId next_level_first = 0;
  // A checkpoint (checker/checkpoint.hpp): the store in id order with parents, the frontier,
  // the ends and edges so far, the counters. Written only between two expansions. One that
  // cannot be written is a warning on stderr: the search goes on without it.
  auto save = [&] {
    try {
      CheckpointWriter w(options.checkpoint, options.fingerprint);
      std::vector<std::uint8_t> held;
      w.number(store.size());
      for (StateId v = 0; v < store.size(); ++v) {
        const Parent p = store.parent(v);
        w.number(p.parent == no_state ? 0 : std::uint64_t{p.parent} + 1);
        w.number(p.action);
        store.read(v, held);
        w.bytes(held);
      }
      frontier.save(w);
      w.number(first_end == no_state ? 0 : std::uint64_t{first_end} + 1);
      w.number(ends.size());
      for (const StateId e : ends) w.number(e);
      w.number(edges.size());
      for (const Edge& e : edges) {
        w.number(e.from);
        w.number(e.to);
        w.number(e.action);
      }
      for (const std::uint64_t v :
           {std::uint64_t{result.stats.transitions}, std::uint64_t{result.stats.depth},
            result.stats.expanded, result.stats.reduced_expanded, std::uint64_t{expanding_depth},
            std::uint64_t{next_level_first}})
        w.number(v);
      w.commit();
    } catch (const CheckpointError& e) {
      std::fprintf(stderr, "warning: %s\n", e.what());
      std::fflush(stderr);
    }
  };
  auto last_save = start;
  if (!options.resume.empty()) {
    // Checked whole (its checksum) on open, then each part against the others and the model
    // before any state is expanded: a file that passes is one this search could have written.
    CheckpointReader r(options.resume, options.fingerprint);
    std::vector<State> initial;
    model.init_states(initial);
    const std::uint64_t n = r.count_below(no_state, 3, "the number of states");
    std::vector<std::uint32_t> depths(n);  // Actions from an initial state, by id.
    std::vector<std::uint8_t> held, root;
    std::vector<StateId> valid_ends;  // Every valid end, in id order.
    StateId roots = 0, last_parent = 0;
    for (StateId v = 0; v < n; ++v) {
      const std::uint64_t parent = r.number_below(v + 1, "a parent");  // Parents come first.
      const auto action =
          static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32, "an action"));
      r.bytes(held);
      if constexpr (!HasCodec<M>)
        if (held.size() != sizeof(State)) r.fail("a state of the wrong size");
      try {
        decode_state(model, held, s);
      } catch (const std::exception& e) {
        r.fail("state " + std::to_string(v) + ": " + e.what());
      }
      // The store splits a state as `encode` leaves it: decoded and encoded again.
      store.encode(s, bytes);
      if (bytes != held) r.fail("a state not encoded as this search encodes it");
      if (parent == 0) {  // The initial states come first, in order, each as the model has it.
        if (v != roots || action >= initial.size() || (v > 0 && action <= last_parent))
          r.fail("an initial state out of place");
        store.encode(initial[action], root);
        if (root != held) r.fail("an initial state that is not one");
        roots = v + 1;
        last_parent = action;
      } else {
        // BFS expands in id order: the parents of later states come later.
        if (options.order == SearchOrder::Bfs && v > roots && parent - 1 < last_parent)
          r.fail("parents out of breadth-first order");
        last_parent = static_cast<StateId>(parent - 1);
        depths[v] = depths[last_parent] + 1;
      }
      // The search stops at a violation, before any checkpoint.
      if (const auto* p = judge.first_failing(s, Expectation::Always))
        r.fail("a state that violates " + std::string(p->name));
      if (model.is_valid_end(s)) valid_ends.push_back(v);
      const auto [id, fresh] = store.insert(
          bytes, Parent{parent == 0 ? no_state : static_cast<StateId>(parent - 1), action});
      if (!fresh || id != v) r.fail("a state stored twice");
    }
    const auto restored = frontier.restore(r, depths);
    for (StateId v = roots; v < n; ++v)
      if (!restored.expanded[store.parent(v).parent]) r.fail("a parent never expanded");
    const std::uint64_t end = r.number_below(n + 1, "the first valid end");
    first_end = end == 0 ? no_state : static_cast<StateId>(end - 1);
    if (first_end != (valid_ends.empty() ? no_state : valid_ends.front()))
      r.fail("the first valid end is not the first state that is one");
    if (terminates == nullptr) valid_ends.clear();  // Kept for termination alone.
    ends.resize(r.count_below(n + 1, 1, "the number of valid ends"));
    for (StateId& e : ends) e = static_cast<StateId>(r.number_below(n, "a valid end"));
    if (ends != valid_ends) r.fail("the valid ends are not the states that are ones");
    // Edges from expanded states, none to themselves; none kept unless asked for.
    edges.resize(r.count_below(keep_edges ? std::uint64_t{1} << 40 : 1, 3, "the number of edges"));
    for (Edge& e : edges) {
      e = {static_cast<StateId>(r.number_below(n, "an edge")),
           static_cast<StateId>(r.number_below(n, "an edge")),
           static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32, "an action"))};
      if (e.from == e.to || !restored.expanded[e.from]) r.fail("an edge the search never drew");
    }
    // The counters: every state but the initial ones found by a transition, every expanded
    // state popped once, BFS's level bookkeeping as the frontier has it.
    result.stats.transitions = r.number();
    result.stats.depth = static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32));
    result.stats.expanded = r.number();
    result.stats.reduced_expanded = r.number();
    expanding_depth = static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32));
    next_level_first = static_cast<StateId>(r.number_below(n + 1, "the next level's start"));
    if (result.stats.transitions < std::max<std::uint64_t>(n - roots, edges.size()))
      r.fail("fewer transitions than states or edges found");
    if (result.stats.depth != restored.max_depth)
      r.fail("the depth is not the deepest expanded state's");
    if (result.stats.expanded != static_cast<std::uint64_t>(std::count(
                                     restored.expanded.begin(), restored.expanded.end(), true)))
      r.fail("the states expanded are not those off the frontier");
    if (result.stats.reduced_expanded > (reduce ? result.stats.expanded : 0))
      r.fail("more states expanded by stubborn sets than expanded");
    if (restored.level ? *restored.level != std::pair{expanding_depth, next_level_first}
                       : expanding_depth > restored.max_depth || next_level_first > n)
      r.fail("the level being expanded is not the frontier's");
    r.end();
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
