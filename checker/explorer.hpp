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
#include <span>
#include <string>
#include <vector>

#include "checker/options.hpp"
#include "checker/process_memory.hpp"
#include "checker/property.hpp"
#include "checker/state_store.hpp"
#include "checker/termination.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

namespace detail {

using Clock = std::chrono::steady_clock;

/// Prints "states, states/s, depth, frontier" about once a second, as SPIN and TLC do.
class Progress {
 public:
  Progress(std::FILE* out, Clock::time_point start) : out_(out), start_(start), last_(start) {}

  void maybe_print(Clock::time_point now, std::uint64_t states, std::uint32_t depth,
                   std::size_t frontier) {
    if (out_ == nullptr || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - start_).count();
    std::fprintf(out_, "progress: %llu states, %.0f states/s, depth %u, frontier %zu, %.0fs\n",
                 static_cast<unsigned long long>(states), static_cast<double>(states) / secs, depth,
                 frontier, secs);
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

/// Follows parents from `id` back to an initial state.
[[nodiscard]] inline std::vector<std::uint32_t> path_to(const StateStore& store, StateId id) {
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

}  // namespace detail

/// Explores the reachable states of `model`, checking `properties`.
template <StorableSystem M>
[[nodiscard("inspect the verdict")]] CheckResult explore(const M& model,
                                                         std::span<const Property<M>> properties,
                                                         const CheckOptions& options = {}) {
  using State = typename M::State;
  const auto start = detail::Clock::now();
  detail::Progress progress(options.progress, start);
  CheckResult result;
  StateStore store;
  detail::Frontier frontier(options.order);
  std::vector<std::uint8_t> bytes, current_bytes;
  State s;

  StateId first_end = no_state;  // The first valid end found: BFS's is a shortest run.
  // Whole-graph properties need every edge and every valid end.
  const Property<M>* terminates = nullptr;
  for (const auto& p : properties)
    if (p.expectation == Expectation::Terminates) terminates = &p;
  std::vector<Edge> edges;
  std::vector<StateId> ends;
  auto finish = [&](Verdict verdict) {
    result.verdict = verdict;
    if (first_end != no_state) result.end_path = detail::path_to(store, first_end);
    result.stats.states = store.size();
    result.stats.seconds = std::chrono::duration<double>(detail::Clock::now() - start).count();
    result.stats.store_bytes = store.memory_bytes();
    result.stats.payload_bytes = store.payload_bytes();
    result.stats.peak_memory_mb = static_cast<double>(peak_rss_bytes()) / (1024.0 * 1024.0);
    return result;
  };
  auto violated = [&](const Property<M>& p, StateId id) {
    result.property = p.name;
    result.path = detail::path_to(store, id);
    return finish(Verdict::Violated);
  };
  auto first_failing = [&](const State& candidate, Expectation kind) -> const Property<M>* {
    for (const auto& p : properties)
      if (p.expectation == kind && !p.holds(model, candidate)) return &p;
    return nullptr;
  };
  // Returns true when a bound stops the search.
  auto over_max_states = [&] {
    if (options.max_states == 0 || store.size() <= options.max_states) return false;
    result.incomplete_reason = "max-states";
    return true;
  };
  auto out_of_bounds = [&](std::uint64_t expanded, std::uint32_t depth) {
    const auto now = detail::Clock::now();  // Every expansion: one can be slow at scale.
    progress.maybe_print(now, store.size(), depth, frontier.size());
    if (options.time_limit_seconds > 0 &&
        std::chrono::duration<double>(now - start).count() >= options.time_limit_seconds) {
      result.incomplete_reason = "time-limit";
      return true;
    }
    if (options.memory_limit_mb != 0 && expanded % 1024 == 0 &&
        current_rss_bytes() >= options.memory_limit_mb * 1024 * 1024) {
      result.incomplete_reason = "memory-limit";
      return true;
    }
    return false;
  };

  std::vector<State> initial;
  model.init_states(initial);
  for (std::uint32_t i = 0; i < initial.size(); ++i) {
    encode_state(model, initial[i], bytes);
    const auto [id, fresh] = store.insert(bytes, Parent{no_state, i});
    if (!fresh) continue;
    if (options.graph != nullptr) options.graph->states.push_back(bytes);
    if (over_max_states()) return finish(Verdict::Incomplete);
    if (model.is_valid_end(initial[i])) {
      if (first_end == no_state) first_end = id;
      if (terminates != nullptr) ends.push_back(id);
    }
    if (const auto* p = first_failing(initial[i], Expectation::Always)) return violated(*p, id);
    frontier.push(id, 0);
  }

  std::uint64_t expanded = 0;
  while (!frontier.empty()) {
    const auto [id, depth] = frontier.pop();
    result.stats.depth = std::max(result.stats.depth, depth);
    if (out_of_bounds(++expanded, depth)) return finish(Verdict::Incomplete);
    const auto stored = store.bytes(id);
    current_bytes.assign(stored.begin(), stored.end());
    decode_state(model, current_bytes, s);
    bool terminal = true;
    const Property<M>* failed = nullptr;
    StateId failed_id = no_state;
    std::uint32_t index = 0;
    for_each_successor(model, s, [&](const auto&, const State& next) {
      const std::uint32_t i = index++;
      if (failed != nullptr || !result.incomplete_reason.empty()) return;
      ++result.stats.transitions;
      encode_state(model, next, bytes);
      if (bytes == current_bytes) return;  // Time passing changes nothing: a self-loop.
      terminal = false;
      const auto [next_id, fresh] = store.insert(bytes, Parent{id, i});
      if (terminates != nullptr) edges.push_back({id, next_id, i});
      if (options.graph != nullptr) {
        options.graph->arcs.push_back({id, next_id});
        if (fresh) options.graph->states.push_back(bytes);
      }
      if (!fresh) return;
      if (over_max_states()) return;
      if (model.is_valid_end(next)) {
        if (first_end == no_state) first_end = next_id;
        if (terminates != nullptr) ends.push_back(next_id);
      }
      if ((failed = first_failing(next, Expectation::Always)) != nullptr) {
        failed_id = next_id;
        return;
      }
      frontier.push(next_id, depth + 1);
    });
    if (failed != nullptr) {
      result.stats.depth = std::max(result.stats.depth, depth + 1);
      return violated(*failed, failed_id);
    }
    if (!result.incomplete_reason.empty()) return finish(Verdict::Incomplete);
    if (terminal && !model.is_valid_end(s))
      if (const auto* p = first_failing(s, Expectation::AtTerminal)) return violated(*p, id);
  }
  if (terminates != nullptr) {
    if (const auto v = check_termination(store.size(), edges, ends)) {
      result.path = detail::path_to(store, v->state);
      const std::size_t first_bad = result.path.size() - 1;
      result.path.insert(result.path.end(), v->tail.begin(), v->tail.end());
      if (!v->cycle.empty()) {
        result.cycle_start = result.path.size() - 1;
        result.path.insert(result.path.end(), v->cycle.begin(), v->cycle.end());
      }
      if (v->kind == TerminationViolation::Kind::Livelock)
        result.detail = "livelock: the cycle returns to an unfinished state forever";
      else
        result.detail = detail::fmt_no_way(first_bad, !v->cycle.empty());
      result.property = terminates->name;
      return finish(Verdict::Violated);
    }
  }
  return finish(Verdict::Holds);
}

}  // namespace sortcheck::checker
