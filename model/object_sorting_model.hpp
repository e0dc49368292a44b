#pragma once
/// The object-sorting protocol as a `checker::TransitionSystem`.
///
/// Semantics (protocol.md §5): `sync` is the paper's simulator, lock-step time units in
/// which every agent runs its communication, then its search or motion module; messages
/// sent in unit t arrive at the start of unit t+1, or with `latency` D at any of t+1..t+D
/// (per-pair FIFO kept). `async` interleaves message deliveries, agent steps and group
/// moves freely, with per-pair FIFO channels.

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "checker/function_ref.hpp"
#include "checker/random.hpp"
#include "checker/simulator.hpp"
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

/// What a property reads, for partial-order reduction's visibility condition (C2): a stubborn
/// set holds no action that could make a property that reads these false again once it was
/// violated, or (termination) change whether the task is finished. docs/reduction.md.
enum ReadMask : std::uint32_t {
  kReadsGroups = 1,     ///< Waiting, moving and helping agents, partners, objects.
  kReadsReplies = 2,    ///< Agents in a REPLY state and their open exchange.
  kReadsFlags = 4,      ///< The overflow and protocol-error flags.
  kReadsDeadlock = 8,   ///< Whether every agent waits with nothing in flight.
  kReadsFinished = 16,  ///< Whether every agent is in FINISH (termination).
  kReadsEverything = 0xFFFFFFFFu,
};
inline constexpr std::uint32_t reduction_safe_reads =
    kReadsGroups | kReadsReplies | kReadsFlags | kReadsDeadlock | kReadsFinished;

/// Per agent i, whether its inbox can never overflow. Lin & Hsu's protocol bounds the
/// messages in flight to i, outside the detection set: from each other agent k, one help
/// per large object k can find, one sub-fin, one busy (answering i's one sub-fin), one
/// will-help (an agent awaiting a reply offers no more) and one accept or reject (answering
/// i's one open offer). When that sum fits the inbox, a delivery into i (which frees a
/// place) commutes with the sends into i that others make; otherwise it does not.
[[nodiscard]] std::vector<bool> inboxes_that_cannot_overflow(const World& world,
                                                             const StrategyTable& strategies);

/// Whether `strategies`' select-partner keeps within its free slots on a sample of offer
/// lists (sizes 1..4, slots 0..3, waiting or not, in several orders of distance).
[[nodiscard]] bool partners_within_slots(const StrategyTable& strategies);

struct ModelOptions {
  Semantics semantics = Semantics::Sync;
  int latency = 1;    ///< sync only: messages arrive 1..latency time units after sending.
  Readings readings;  ///< The open rules of the paper (model/readings.hpp).
  /// Keep the history the timed claims need (WorldState::monitors). Adds states.
  bool monitors = false;
};

class ObjectSortingModel {
 public:
  using State = WorldState;
  using Action = model::Action;

  ObjectSortingModel(World world, StrategyTable strategies, ModelOptions options = {});

  /// The scenario's initial state, or the one starting_at() gave.
  void init_states(std::vector<State>& out) const;
  /// This model with `s`, a state it reaches, as its one initial state: a search of it
  /// explores what is reachable from `s` (the explorer's "check from here"). The timed
  /// claims' history is part of the state (WorldState::monitors), so a property judged on
  /// a state is judged as it is on the run through `s`.
  [[nodiscard]] ObjectSortingModel starting_at(State s) const;
  void actions(const State& s, std::vector<Action>& out) const;
  [[nodiscard]] State next_state(const State& s, const Action& a) const;
  using SuccessorVisitor = checker::FunctionRef<void(const Action&, const State&)>;
  /// Calls `visit` for each (action, successor) in the order of `actions(s)`, reusing one
  /// scratch state.
  void for_each_successor(const State& s, SuccessorVisitor visit) const;
  void successors(const State& s, std::vector<std::pair<Action, State>>& out) const;

  // ---- partial-order reduction (async only; docs/reduction.md) ----
  /// True if a stubborn set can be sound for properties that read `reads` (ReadMask bits):
  /// async semantics, and no bit this model cannot keep invisible.
  [[nodiscard]] bool reduction_applies(std::uint32_t reads) const;
  /// The same for any model built with `options`: what config::configure() decides by.
  [[nodiscard]] static bool reduction_applies(const ModelOptions& options, std::uint32_t reads);
  /// Calls `visit` for the successors of a stubborn set of `s` smaller than all enabled
  /// actions, in the order of `reduced_actions(s)`, and returns true; or returns false,
  /// visiting nothing, when no such set is known to be safe here.
  bool for_each_reduced_successor(const State& s, std::uint32_t reads,
                                  SuccessorVisitor visit) const;
  /// The actions `for_each_reduced_successor(s, reads)` visits (empty if it returns false).
  void reduced_actions(const State& s, std::uint32_t reads, std::vector<Action>& out) const;
  /// The task is finished: every agent is in FINISH.
  [[nodiscard]] bool is_valid_end(const State& s) const;

  void encode(const State& s, std::vector<std::uint8_t>& out) const;
  /// The encoding's parts (model/state_codec.hpp): one per agent, then the objects.
  [[nodiscard]] std::size_t part_count() const {
    return static_cast<std::size_t>(world_.agent_count()) + 1;
  }
  /// `encode`, writing where each part ends into `part_ends` (part_count() entries).
  void encode_parts(const State& s, std::vector<std::uint8_t>& out,
                    std::span<std::uint32_t> part_ends) const;
  [[nodiscard]] State decode(std::span<const std::uint8_t> bytes) const;
  void decode_into(std::span<const std::uint8_t> bytes, State& s) const;
  /// `decode_into` for bytes this model's `encode` wrote (a store's own), without the range
  /// checks that bytes from elsewhere (a checkpoint) need.
  void decode_stored(std::span<const std::uint8_t> bytes, State& s) const;

  /// `next_state`, recording per agent what happened, for traces.
  [[nodiscard]] State next_state_logged(const State& s, const Action& a, StepLog& log) const;
  /// The successor of `s` by `a` if `a` is one of `actions(s)`, found without listing them
  /// (a sync time unit of many agents has as many actions as ways to break its ties).
  [[nodiscard]] std::optional<State> legal_successor(const State& s, const Action& a) const;

  // ---- random runs (checker/simulator.hpp) ----
  /// One random step in place: a uniform draw among the enabled actions (async), or the
  /// time unit (sync), with every choice inside drawn uniformly. Writes the action taken to
  /// `taken` and adds the messages it sent to `tally` (if set). False: `s` has no successor.
  bool random_step(State& s, checker::Random& rng, Action& taken,
                   MessageTally* tally = nullptr) const;

  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] const StrategyTable& strategies() const { return strategies_; }
  [[nodiscard]] const ModelOptions& options() const { return options_; }

 private:
  /// Applies `a` (its `choices` ignored: `chooser` resolves them). False if it is a no-op.
  /// `log` and `tally` may be null.
  bool apply(State& s, const Action& a, Chooser& chooser, StepLog* log,
             MessageTally* tally = nullptr) const;
  void tick(State& s, Chooser& chooser, StepLog* log, MessageTally* tally) const;
  /// Sync: the end of a time unit, for the timed claims' monitors.
  void update_monitors(State& s) const;
  void deliver(State& s, const Action& a, Chooser& chooser, StepLog* log,
               MessageTally* tally) const;
  /// The actions before their choices are resolved, in canonical order.
  void candidates(const State& s, std::vector<Action>& out) const;
  /// Visits every resolution of the choices of base action `a` (none if it is a no-op).
  void expand(const State& s, const Action& a, SuccessorVisitor visit) const;
  struct SuccessorMemo;
  /// Chooses a stubborn set for `s`, or returns false; `memo` holds every candidate's
  /// successors it built and the set's candidates (model/reduction.cpp).
  bool stubborn_set(const State& s, std::uint32_t reads, SuccessorMemo& memo) const;

  World world_;
  StrategyTable strategies_;
  ModelOptions options_;
  /// select-partner took no more offers than its free slots on every sample tried
  /// (model/reduction.cpp): the reduction's rules for joining a group rely on it.
  bool partners_within_slots_ = false;
  std::vector<bool> inbox_cannot_overflow_;  ///< inboxes_that_cannot_overflow, per agent.
  std::optional<State> start_;               ///< starting_at()'s state, if it gave one.
};

static_assert(checker::TransitionSystem<ObjectSortingModel>);
static_assert(checker::HasSuccessorVisitor<ObjectSortingModel>);
static_assert(checker::HasCodec<ObjectSortingModel>);
static_assert(checker::HasSampling<ObjectSortingModel>);

}  // namespace sortcheck::model
