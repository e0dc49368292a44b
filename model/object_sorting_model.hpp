#pragma once
/// The object-sorting protocol as a `checker::TransitionSystem`.
///
/// Semantics (protocol.md §5): `sync` is the paper's simulator, lock-step time units in
/// which every agent runs its communication, then its search or motion module; messages
/// sent in unit t arrive at the start of unit t+1, or with `latency` D at any of t+1..t+D
/// (per-pair FIFO kept). `async` interleaves message deliveries, agent steps and group
/// moves freely, with per-pair FIFO channels.

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "checker/function_ref.hpp"
#include "checker/transition_system.hpp"
#include "model/action.hpp"
#include "model/engine.hpp"
#include "model/scenario.hpp"
#include "model/step_log.hpp"
#include "model/strategies/strategy_set.hpp"
#include "model/world_state.hpp"

namespace sortcheck::model {

enum class Semantics { Sync, Async };

[[nodiscard]] constexpr std::string_view semantics_name(Semantics s) {
  return s == Semantics::Sync ? "sync" : "async";
}

struct ModelOptions {
  Semantics semantics = Semantics::Sync;
  int latency = 1;  ///< sync only: messages arrive 1..latency time units after sending.
  DetectionMode detection = DetectionMode::Timeout;  ///< `detection` set only.
  /// Keep the history the timed claims need (WorldState::monitors). Adds states.
  bool monitors = false;
};

class ObjectSortingModel {
 public:
  using State = WorldState;
  using Action = model::Action;

  ObjectSortingModel(World world, StrategyTable strategies, ModelOptions options = {});

  void init_states(std::vector<State>& out) const;
  void actions(const State& s, std::vector<Action>& out) const;
  [[nodiscard]] State next_state(const State& s, const Action& a) const;
  using SuccessorVisitor = checker::FunctionRef<void(const Action&, const State&)>;
  /// Calls `visit` for each (action, successor) in the order of `actions(s)`, reusing one
  /// scratch state.
  void for_each_successor(const State& s, SuccessorVisitor visit) const;
  void successors(const State& s, std::vector<std::pair<Action, State>>& out) const;
  /// The task is finished: every agent is in FINISH.
  [[nodiscard]] bool is_valid_end(const State& s) const;

  void encode(const State& s, std::vector<std::uint8_t>& out) const;
  [[nodiscard]] State decode(std::span<const std::uint8_t> bytes) const;
  void decode_into(std::span<const std::uint8_t> bytes, State& s) const;

  /// `next_state`, recording per agent what happened, for traces.
  [[nodiscard]] State next_state_logged(const State& s, const Action& a, StepLog& log) const;

  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] const StrategyTable& strategies() const { return strategies_; }
  [[nodiscard]] const ModelOptions& options() const { return options_; }

 private:
  /// Applies `a` (its `choices` ignored: `chooser` resolves them). False if it is a no-op.
  bool apply(State& s, const Action& a, Chooser& chooser, StepLog* log) const;
  void tick(State& s, Chooser& chooser, StepLog* log) const;
  /// Sync: the end of a time unit, for the timed claims' monitors.
  void update_monitors(State& s) const;
  void deliver(State& s, const Action& a, Chooser& chooser, StepLog* log) const;
  /// The actions before their choices are resolved, in canonical order.
  void candidates(const State& s, std::vector<Action>& out) const;

  World world_;
  StrategyTable strategies_;
  ModelOptions options_;
};

static_assert(checker::TransitionSystem<ObjectSortingModel>);
static_assert(checker::HasSuccessorVisitor<ObjectSortingModel>);
static_assert(checker::HasCodec<ObjectSortingModel>);

}  // namespace sortcheck::model
