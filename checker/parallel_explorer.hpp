#pragma once
/// The parallel exact search (`CheckOptions::threads > 1`): a level-synchronous BFS.
///
/// The ids of one BFS level form a range of the shared store (`ParallelStore`: a
/// `ConcurrentTreeStore` of shared parts, or a `ConcurrentStateStore`); workers take chunks
/// of it from an atomic counter, expand them, and insert successors into the store.
/// The next level is the range of ids first handed out during this one. So every level
/// holds the same states as the sequential BFS's: the cycle proviso's "new or one level
/// deeper" is "id at least the level's end", decided by the insert itself (a state another
/// worker inserted during this level is one level deeper, which is allowed).
///
/// A violation does not stop the level: it ends when every state of it is expanded, and
/// the violation reported is the shallowest, then the one with the smallest (parent id,
/// action code). Bounds stop every worker at once. Edges for termination are collected per
/// worker and merged. Progress is printed by worker 0 only.

#include <algorithm>
#include <atomic>
#include <exception>
#include <iterator>
#include <limits>
#include <span>
#include <thread>
#include <tuple>
#include <vector>

#include "checker/explorer.hpp"
#include "checker/parallel_store.hpp"

namespace sortcheck::checker::detail {

/// A violation found during one level. Smaller `key()` wins.
template <class P>
struct Candidate {
  std::uint32_t depth = std::numeric_limits<std::uint32_t>::max();
  StateId parent = no_state;  ///< Of the violating state.
  std::uint32_t code = std::numeric_limits<std::uint32_t>::max();
  StateId state = no_state;
  const P* property = nullptr;
  [[nodiscard]] auto key() const { return std::tuple(depth, parent, code); }
  void offer(const Candidate& c) {
    if (property == nullptr || c.key() < key()) *this = c;
  }
};

/// Moves every worker's edges (`w.edges.edges()`) into `out`, in the sequential search's
/// order: by source, then by action. Each worker's come in the order it expanded (its
/// chunks are taken in id order, a state's actions in order), so a merge gives that order
/// without sorting them all; a list out of order is sorted with the rest instead.
template <class Worker>
void merge_edges(std::vector<Worker>& workers, std::vector<Edge>& out) {
  const auto before = [](const Edge& a, const Edge& b) {
    return std::tie(a.from, a.action) < std::tie(b.from, b.action);
  };
  std::vector<std::vector<Edge>*> lists;
  bool sorted = true;
  for (Worker& w : workers)
    if (!w.edges.edges().empty()) {
      lists.push_back(&w.edges.edges());
      sorted = sorted && std::is_sorted(lists.back()->begin(), lists.back()->end(), before);
    }
  if (!sorted || lists.size() > 2) {
    for (auto* list : lists) {
      const bool was_sorted = out.empty() || before(out.back(), list->front());
      out.insert(out.end(), list->begin(), list->end());
      *list = {};
      sorted = sorted && was_sorted;
    }
    if (!sorted) std::sort(out.begin(), out.end(), before);
    return;
  }
  if (lists.size() == 2)
    std::merge(lists[0]->begin(), lists[0]->end(), lists[1]->begin(), lists[1]->end(),
               std::back_inserter(out), before);
  else if (lists.size() == 1)
    out.insert(out.end(), lists[0]->begin(), lists[0]->end());
  for (auto* list : lists) *list = {};
}

template <StorableSystem M>
CheckResult explore_parallel(const M& model, std::span<const Property<M>> properties,
                             const CheckOptions& options) {
  using State = typename M::State;
  const unsigned threads = options.threads;
  const auto start = Clock::now();
  Progress progress(options.progress, start, options.progress_label);
  CheckResult result;
  result.stats.threads = threads;
  ParallelStore<M> store(model, threads);
  // Termination's edge lists ask it before they double, as the one-thread search's does.
  GrowthBudget edge_budget(mib_to_bytes(options.memory_limit_mb));

  const Judge<M> judge(model, properties);
  const Property<M>* const terminates = judge.terminates();
  const StateBound state_bound(options.max_states);
  const ReductionLayer<M> layer(model, options, judge.reads());

  struct alignas(64) Worker {  // Its own cache lines: the counters are hot.
    std::vector<std::uint8_t> bytes, current_bytes;
    std::vector<std::pair<StateId, std::uint32_t>> arcs;
    State s;
    EdgeList edges;  // Asks `edge_budget`, shared.
    std::vector<StateId> ends;
    StateId first_end = no_state;  // The smallest id of a valid end: a shallowest one.
    Candidate<Property<M>> failed;
    std::uint64_t transitions = 0, expanded = 0, reduced_expanded = 0;
    std::exception_ptr error;
    StateId error_state = no_state;  ///< The state being expanded when `error` was raised.
  };
  std::vector<Worker> workers(threads);
  for (Worker& w : workers) w.edges.set_budget(&edge_budget);

  // Why the search stopped early: a bound, or a worker's exception; the first one holds.
  std::atomic<Bound> stop{Bound::None};
  auto stop_for = [&](Bound why) {
    Bound expected = Bound::None;
    stop.compare_exchange_strong(expected, why);
  };

  auto finish = [&](Verdict verdict) {
    StateId first_end = no_state;
    for (const Worker& w : workers) {
      first_end = std::min(first_end, w.first_end);
      result.stats.transitions += w.transitions;
      result.stats.expanded += w.expanded;
      result.stats.reduced_expanded += w.reduced_expanded;
    }
    if (!ended_on_exception(result)) result.stop = stop_of(stop.load());
    std::optional<std::vector<std::uint32_t>> end;
    if (first_end != no_state) end = path_to(store, first_end);
    return finish_search(result, verdict, layer, std::move(end), figures_of(store), state_bound,
                         start);
  };
  auto violated = [&](const Property<M>& p, StateId id) {
    result.property = p.name;
    result.path = path_to(store, id);
    return finish(Verdict::Violated);
  };
  // A fresh state `id`: over the state bound, or checked. Returns false to stop.
  auto admit = [&](Worker& me, const State& state, StateId id) {
    if (state_bound.passed(std::uint64_t{id} + 1)) {
      stop_for(Bound::MaxStates);
      return false;
    }
    if (model.is_valid_end(state)) {
      me.first_end = std::min(me.first_end, id);
      if (terminates != nullptr) me.ends.push_back(id);
    }
    return true;
  };

  // Level 0, on this thread, as the sequential search does it.
  {
    Worker& me = workers[0];
    std::vector<State> initial;
    model.init_states(initial);
    for (std::uint32_t i = 0; i < initial.size(); ++i) {
      store.encode(0, initial[i], me.bytes);
      const auto [id, fresh] = store.insert(0, me.bytes, Parent{no_state, i});
      if (!fresh) continue;
      if (!admit(me, initial[i], id)) return finish(Verdict::Incomplete);
      if (const auto* p = judge.first_failing(initial[i], Expectation::Always))
        return violated(*p, id);
    }
  }

  // Expands state `id` of the level at `depth`, whose next level starts at `next_first`.
  auto expand = [&](Worker& me, std::size_t w, StateId id, std::uint32_t depth,
                    StateId next_first) {
    store.read_state(w, id, me.current_bytes, me.s);
    const State& s = me.s;
    bool terminal = true;
    auto stopped = [&] { return stop.load(std::memory_order_relaxed) != Bound::None; };
    auto visit = [&](const State& next, std::uint32_t code) -> std::pair<StateId, bool> {
      ++me.transitions;
      store.encode(w, next, me.bytes);
      if (is_self_loop(me.bytes, me.current_bytes)) return {id, false};
      terminal = false;
      const auto [next_id, fresh] = store.insert(w, me.bytes, Parent{id, code});
      if (!fresh || !admit(me, next, next_id)) return {next_id, fresh};
      if (const auto* p = judge.first_failing(next, Expectation::Always))
        me.failed.offer({depth + 1, id, code, next_id, p});
      return {next_id, fresh};
    };
    auto record = [&](StateId to, std::uint32_t code) {
      if (to == id || terminates == nullptr) return;
      if (!me.edges.add({id, to, code})) stop_for(Bound::MemoryLimit);
    };
    ++me.expanded;
    // The stubborn set and its proviso, as in `explore`: a successor seen before is one
    // level deeper when its id is from this level on.
    if (layer.expand(s, id, terminal, me.arcs, visit, record, stopped,
                     [&](StateId to) { return to >= next_first; }))
      ++me.reduced_expanded;
    if (!stopped() && terminal)
      if (const auto* p = judge.failing_at_terminal(s)) {
        const Parent from = store.parent(id);
        me.failed.offer({depth, from.parent, from.action, id, p});
      }
  };

  StateId level_first = 0;
  auto level_end = static_cast<StateId>(store.size());
  for (std::uint32_t depth = 0; level_first < level_end; ++depth) {
    result.stats.depth = depth;
    const StateId level_size = level_end - level_first;
    const StateId chunk = std::clamp<StateId>(level_size / (threads * 8), 1, 256);
    std::atomic<StateId> next_chunk{level_first};
    auto work = [&](std::size_t w) {
      Worker& me = workers[w];
      StateId current = no_state;
      try {
        Bounds bounds(options, start);
        while (stop.load(std::memory_order_relaxed) == Bound::None) {
          const StateId first = next_chunk.fetch_add(chunk, std::memory_order_relaxed);
          if (first >= level_end) return;
          const StateId last = std::min<StateId>(level_end, first + chunk);
          for (StateId id = first; id < last; ++id) {
            const auto now = Clock::now();  // Every expansion: one can be slow at scale.
            // Only when asked for: its figures read counters the workers keep writing.
            if (w == 0 && options.progress != nullptr)
              progress.maybe_print(
                  now, store.size(), depth,
                  level_end - std::min(level_end, next_chunk.load()) + (store.size() - level_end));
            if (const Bound b = bounds.passed(now); b != Bound::None) stop_for(b);
            if (stop.load(std::memory_order_relaxed) != Bound::None) return;
            current = id;
            expand(me, w, id, depth, level_end);
          }
        }
      } catch (...) {
        me.error = std::current_exception();
        me.error_state = current;
        stop_for(Bound::Interrupted);  // Stops the others; the exception is recorded below.
      }
    };
    if (level_size >= threads * 8) {
      // Threads lent to the race's worker (checker/race.hpp) sit this level out.
      const unsigned lent = options.lent_threads != nullptr ? options.lent_threads->load() : 0;
      const unsigned active = threads - std::min(lent, threads - 1);
      std::vector<std::jthread> pool;
      try {
        for (std::size_t w = 1; w < active; ++w) pool.emplace_back(work, w);
      } catch (...) {  // A thread that cannot start: the others stop; joined on the way out.
        stop_for(Bound::Interrupted);
        throw;
      }
      work(0);
    } else {
      work(0);  // Too small a level to share.
    }
    Candidate<Property<M>> failed;
    for (Worker& me : workers) {
      if (me.error) {  // The model failed on a state: an internal error, never a verdict.
        try {
          std::rethrow_exception(me.error);
        } catch (...) {
          record_exception(result);
        }
        if (result.stop == Stop::InternalError && me.error_state != no_state)
          result.path = path_to(store, me.error_state);
        return finish(Verdict::Incomplete);
      }
      if (me.failed.property != nullptr) failed.offer(me.failed);
    }
    if (failed.property != nullptr) {
      result.stats.depth = failed.depth;
      return violated(*failed.property, failed.state);
    }
    if (stop.load() != Bound::None) return finish(Verdict::Incomplete);
    store.reclaim();  // Every worker is joined: no lookup reads a replaced table.
    level_first = level_end;
    level_end = static_cast<StateId>(store.size());
  }

  if (terminates != nullptr) {
    std::vector<Edge> edges;
    std::vector<StateId> ends;
    std::size_t total = 0;
    for (const Worker& me : workers) total += me.edges.edges().size();
    // The merged list is one more copy of them all: asked once, before it is made.
    if (!edge_budget.allows(total * sizeof(Edge))) {
      stop_for(Bound::MemoryLimit);
      return finish(Verdict::Incomplete);
    }
    edges.reserve(total);
    merge_edges(workers, edges);
    for (Worker& me : workers) {
      ends.insert(ends.end(), me.ends.begin(), me.ends.end());
      me.ends = {};
    }
    std::sort(ends.begin(), ends.end());
    if (const auto verdict = judge_termination(result, store, edges, ends, options, start, progress,
                                               terminates->name))
      return finish(*verdict);
  }
  return finish(Verdict::Holds);
}

}  // namespace sortcheck::checker::detail
