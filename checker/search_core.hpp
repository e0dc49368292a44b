#pragma once
/// The rules every search shares (docs/architecture.md): which property a state fails
/// first, when a successor is time passing and nothing else, the state bound, the
/// reduction layer with its cycle proviso, the edge list termination reads, and how a
/// search ends. The searches (explorer.hpp, parallel_explorer.hpp, approximate_explorer.hpp,
/// distributed_explorer.hpp, simulator.hpp) differ in their frontier, store and scheduling
/// only; each calls these instead of writing a rule again.

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "checker/bounds.hpp"
#include "checker/options.hpp"
#include "checker/process_memory.hpp"
#include "checker/property.hpp"
#include "checker/state_store.hpp"
#include "checker/termination.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker {

/// A search's properties, sorted once by when they are judged.
template <TransitionSystem M>
class Judge {
 public:
  using State = typename M::State;

  Judge(const M& model, std::span<const Property<M>> properties)
      : model_(model), properties_(properties) {
    for (const auto& p : properties) {
      reads_ |= p.reads;
      if (p.expectation == Expectation::Terminates) terminates_ = &p;
    }
  }

  /// The first property of kind `kind` (in selection order) that `s` violates, or null.
  [[nodiscard]] const Property<M>* first_failing(const State& s, Expectation kind) const {
    for (const auto& p : properties_)
      if (p.expectation == kind && !p.holds(model_, s)) return &p;
    return nullptr;
  }
  /// For a state with no successor but itself: the first `AtTerminal` property it fails,
  /// unless it is a valid end (the task finished), where none is judged.
  [[nodiscard]] const Property<M>* failing_at_terminal(const State& s) const {
    return model_.is_valid_end(s) ? nullptr : first_failing(s, Expectation::AtTerminal);
  }
  /// The whole-graph property (termination), if one is selected.
  [[nodiscard]] const Property<M>* terminates() const { return terminates_; }
  /// The OR of the properties' `reads`: what a reduction must keep visible.
  [[nodiscard]] std::uint32_t reads() const { return reads_; }
  /// The position of `p` (one of these properties) in the selection.
  [[nodiscard]] std::uint32_t index_of(const Property<M>* p) const {
    return static_cast<std::uint32_t>(p - properties_.data());
  }
  [[nodiscard]] std::span<const Property<M>> properties() const { return properties_; }

 private:
  const M& model_;
  std::span<const Property<M>> properties_;
  std::uint32_t reads_ = 0;
  const Property<M>* terminates_ = nullptr;
};

/// Time passing changes nothing: a successor encoded as its state is a self-loop. It is
/// no new state and no edge, and does not make its state non-terminal.
[[nodiscard]] inline bool is_self_loop(std::span<const std::uint8_t> next,
                                       std::span<const std::uint8_t> current) {
  return std::ranges::equal(next, current);
}

/// The state bound (`CheckOptions::max_states`, 0 for none): a search examines at most
/// `max` states. The insertion that finds one more may store it, but it is never judged
/// nor expanded, and it is not counted.
class StateBound {
 public:
  explicit StateBound(std::uint64_t max) : max_(max) {}
  /// Whether `stored` states (the one just found included) pass the bound.
  [[nodiscard]] bool passed(std::uint64_t stored) const { return max_ != 0 && stored > max_; }
  /// The states a search that stored `stored` reports.
  [[nodiscard]] std::uint64_t counted(std::uint64_t stored) const {
    return passed(stored) ? max_ : stored;
  }

 private:
  std::uint64_t max_;
};

/// A parent's or an edge's action code with this bit set names the action by its index in
/// the reduced list (`reduced_actions`), not in the full one.
inline constexpr std::uint32_t reduced_bit = std::uint32_t{1} << 31;

/// The partial-order reduction as a layer over the model (after LTSmin's PINS-to-PINS
/// layers): the model offers stubborn sets (HasReduction), the search answers the cycle
/// proviso, and this layer decides, in one place, whether a set stands. Active when
/// `CheckOptions::reduce` asks for it, the model has a reduction and it keeps every
/// property's reads invisible (`reduction_applies`).
template <TransitionSystem M>
class ReductionLayer {
 public:
  using State = typename M::State;

  ReductionLayer(const M& model, const CheckOptions& options, std::uint32_t reads)
      : model_(model), reads_(reads) {
    if constexpr (HasReduction<M>)
      active_ = options.reduce == Reduction::Por && model.reduction_applies(reads);
  }

  [[nodiscard]] bool active() const { return active_; }

  /// Visits the successors of a stubborn set of `s`, as `visit(code, successor)` with
  /// codes carrying reduced_bit, and returns true; or visits nothing and returns false
  /// (inactive, or the model has no set smaller than every action).
  template <class Visit>
  bool for_each_stubborn_successor(const State& s, Visit&& visit) const {
    if constexpr (HasReduction<M>) {
      if (!active_) return false;
      std::uint32_t index = 0;
      return model_.for_each_reduced_successor(
          s, reads_, [&](const auto&, const State& next) { visit(index++ | reduced_bit, next); });
    } else {
      (void)s;
      (void)visit;
      return false;
    }
  }

  /// Whether an offered stubborn set stands: it moves (`terminal` is false: a successor is
  /// not a self-loop), no successor is a self-loop, and every successor passes the
  /// search's cycle proviso (C3: every cycle of the reduced graph has a state expanded in
  /// full). The search answers C3 for its order: BFS, every successor new or one level
  /// deeper (around a cycle the depth cannot rise at every step, after Bošnački and
  /// Holzmann 2005); DFS, every successor new (the state of a cycle expanded last sees its
  /// successor on the cycle visited before).
  [[nodiscard]] static constexpr bool stands(bool offered, bool terminal, bool self_loop,
                                             bool proviso) {
    return offered && !terminal && !self_loop && proviso;
  }

  /// Expands `s` (stored as `id`): by a stubborn set where it stands, else in full.
  /// `visit(next, code)` handles one successor and returns its id and whether it is new
  /// (it clears `terminal` unless the successor is `s` itself); `record(to, code)` keeps an
  /// edge of the expansion that stands; `deeper(to)` answers the BFS half of the proviso
  /// for a successor seen before (always false under DFS); `arcs` is scratch. Returns true
  /// if the stubborn set stood. States inserted by a set that fell keep their reduced
  /// parent, which replays the same.
  template <class Visit, class Record, class Stopped, class Deeper>
  bool expand(const State& s, StateId id, bool& terminal,
              std::vector<std::pair<StateId, std::uint32_t>>& arcs, Visit&& visit, Record&& record,
              Stopped&& stopped, Deeper&& deeper) const {
    bool stood = false;
    if (active_) {
      arcs.clear();
      bool self_loop = false, proviso = true;
      const bool offered =
          for_each_stubborn_successor(s, [&](std::uint32_t code, const State& next) {
            if (stopped()) return;
            const auto [next_id, fresh] = visit(next, code);
            if (next_id == id)
              self_loop = true;
            else if (!fresh && !(next_id != no_state && deeper(next_id)))
              proviso = false;
            arcs.push_back({next_id, code});
          });
      stood = stands(offered, terminal, self_loop, proviso);
      if (stood)
        for (const auto& [to, code] : arcs) record(to, code);
      else
        terminal = true;
    }
    if (!stood && !stopped()) {
      std::uint32_t index = 0;
      for_each_successor(model_, s, [&](const auto&, const State& next) {
        const std::uint32_t code = index++;
        if (stopped()) return;
        record(visit(next, code).first, code);
      });
    }
    return stood;
  }

  /// Rewrites a path of action codes (initial-state index, then codes) into indices of the
  /// full action lists, by replaying it: traces are always over `actions(s)`.
  [[nodiscard]] std::vector<std::uint32_t> full_path(std::vector<std::uint32_t> path) const {
    if constexpr (HasReduction<M>) {
      if (!active_ || path.empty()) return path;
      std::vector<State> initial;
      model_.init_states(initial);
      State s = initial.at(path[0]);
      std::vector<typename M::Action> full, reduced;
      for (std::size_t k = 1; k < path.size(); ++k) {
        full.clear();
        model_.actions(s, full);
        std::size_t index = path[k];
        if ((path[k] & reduced_bit) != 0) {
          reduced.clear();
          model_.reduced_actions(s, reads_, reduced);
          const auto& a = reduced.at(path[k] & ~reduced_bit);
          index = static_cast<std::size_t>(std::find(full.begin(), full.end(), a) - full.begin());
          assert(index < full.size() && "a reduced action is one of the full list");
          path[k] = static_cast<std::uint32_t>(index);
        }
        s = model_.next_state(s, full.at(index));
      }
    }
    return path;
  }

 private:
  const M& model_;
  std::uint32_t reads_;
  bool active_ = false;
};

/// The edges termination's analysis (and a drawing) reads, from the expanded states, none
/// to itself. The list grows by doubling; each doubling is asked of `budget`, as a store's
/// index is (`--memory-limit`).
class EdgeList {
 public:
  explicit EdgeList(GrowthBudget* budget = nullptr) : budget_(budget) {}
  void set_budget(GrowthBudget* budget) { budget_ = budget; }
  /// Keeps `e`; false (and nothing kept) when the budget refuses the list's growth.
  [[nodiscard]] bool add(const Edge& e) {
    if (edges_.size() == edges_.capacity() && budget_ != nullptr &&
        !budget_->allows(2 * std::max<std::size_t>(edges_.capacity(), 64) * sizeof(Edge)))
      return false;
    edges_.push_back(e);
    return true;
  }
  [[nodiscard]] std::vector<Edge>& edges() { return edges_; }
  [[nodiscard]] const std::vector<Edge>& edges() const { return edges_; }

 private:
  std::vector<Edge> edges_;
  GrowthBudget* budget_;
};

/// What a search's store held when it ended.
struct StoreFigures {
  std::uint64_t states = 0, store_bytes = 0, payload_bytes = 0;
};
template <class Store>
[[nodiscard]] StoreFigures figures_of(const Store& store) {
  return {store.size(), store.memory_bytes(), store.payload_bytes()};
}

/// Ends a search with `verdict`: the paths over the full action lists (`end` is the path
/// to the first valid end found, if any), the store's figures counted under the state
/// bound, the seconds since `start`, the process's peak memory.
template <TransitionSystem M>
CheckResult& finish_search(CheckResult& result, Verdict verdict, const ReductionLayer<M>& layer,
                           std::optional<std::vector<std::uint32_t>> end, StoreFigures figures,
                           const StateBound& bound, Clock::time_point start) {
  result.verdict = verdict;
  if (end) result.end_path = layer.full_path(std::move(*end));
  if (!result.path.empty()) result.path = layer.full_path(std::move(result.path));
  result.stats.reduced = layer.active();
  result.stats.states = bound.counted(figures.states);
  result.stats.store_bytes = figures.store_bytes;
  result.stats.payload_bytes = figures.payload_bytes;
  result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.stats.peak_memory_mb = static_cast<double>(peak_rss_bytes()) / (1024.0 * 1024.0);
  return result;
}

}  // namespace sortcheck::checker
