#pragma once
/// The agents' search, motion and communication modules (the reconstructed Figure 1),
/// acting on a mutable world state. Both semantics are schedules over these operations.

#include <cstdint>
#include <span>
#include <string>
#include <type_traits>

#include "model/readings.hpp"
#include "model/scenario.hpp"
#include "model/step_log.hpp"
#include "model/strategies/strategy_set.hpp"
#include "model/world_state.hpp"

namespace sortcheck::model {

class Engine {
 public:
  /// `log` may be null.
  Engine(const World& world, const StrategyTable& strategies, WorldState& state, Chooser& chooser,
         StepLog* log, const Readings& readings)
      : world_(world),
        strategies_(strategies),
        s_(state),
        chooser_(chooser),
        log_(log),
        readings_(readings) {}

  /// Communication module: `e.to` handles one delivered message other than will-help.
  void receive(const Envelope& e);
  /// Communication module: `finder` handles the will-help messages delivered together.
  void receive_offers(AgentId finder, std::span<const Envelope> offers);
  /// One time unit of agent `a`'s own activity. Returns false when it has nothing to do.
  bool step(AgentId a);
  /// False only if `step(a)` would surely do nothing: a cheap filter before copying a state.
  [[nodiscard]] static bool may_step(const World& world, const StrategyTable& strategies,
                                     const Readings& readings, const WorldState& s, AgentId a);
  /// Motion module: the complete group carrying object `o` moves it one cell.
  bool carry(ObjectId o);
  /// `detection=ideal`'s oracle: no message is in flight, no group moves, and no agent's
  /// step would act but by its waiting scheme (or by counting Theorem 1's clock).
  [[nodiscard]] static bool only_scheme_can_act(const World& world, const StrategyTable& strategies,
                                                const Readings& readings, const WorldState& s);

  /// Messages sent from now on wait in an outbox until `flush_outbox`, if `buffer` is set.
  void buffer_sends(bool buffer) { buffer_ = buffer; }
  /// Moves buffered messages into flight, keeping the canonical (to, from) order.
  void flush_outbox();
  /// Counts every message sent from now on into `tally` (may be null: no counting).
  void count_sends(MessageTally* tally) { tally_ = tally; }

 private:
  friend class SchemeContext;  // A set's waiting scheme acts through it (model/scheme_context.hpp).

  void send(Envelope e);
  /// Messages in flight (or buffered) to `to`, this send included from the next call on.
  [[nodiscard]] int queued_to(AgentId to);
  void broadcast(AgentId from, MessageKind kind, ObjectId object);
  /// Moves agent `a` to phase `p` (Figure 1's transition), logged for traces.
  void enter(AgentId a, Phase p);
  /// Logs what agent `a`'s `module` did; `text` is a string or a callable making one, called
  /// only when there is a log (exploration runs without one).
  template <class Text>
  void note(AgentId a, std::string_view module, Text&& text) {
    if (log_ == nullptr) return;
    if constexpr (std::is_invocable_v<Text>)
      note_text(a, module, text());
    else
      note_text(a, module, std::string(text));
  }
  void note_text(AgentId a, std::string_view module, std::string text);
  [[nodiscard]] bool knows_all_sub_fin(AgentId a) const;
  void set_sub_fin(AgentId a, AgentId finished);
  [[nodiscard]] LocalView view_of(AgentId a) const;
  /// Object `o`'s help request as agent `a` sees it.
  [[nodiscard]] HelpRequest request_for(AgentId a, ObjectId o) const;

  bool offer_help(AgentId a);
  /// `leave=when-accepted`: `a` offers to help `requester` with `o` and keeps its place.
  void offer_keeping_place(AgentId a, AgentId requester, ObjectId o);
  /// `leave=when-accepted`: the answer to the offer of waiting agent `a`.
  void accepted_keeping_place(AgentId a, ObjectId o);
  void rejected_keeping_place(AgentId a);
  /// The group waiting at `o` is complete: all of it starts moving.
  void move_group(ObjectId o);
  /// The agents waiting at an object, and whether one of them keeps its place there while
  /// an offer of its own awaits its answer (`leave=when-accepted`): then the group holds.
  struct WaitingGroup {
    int size = 0;
    bool answer_out = false;
  };
  [[nodiscard]] WaitingGroup waiting_at(ObjectId o, AgentId except = no_agent) const;
  /// `stale-help=expire`: drops the helps `a` holds for objects that need no more agents.
  void expire_stale_helps(AgentId a);
  /// Agent `a` leaves the group at its object to offer help elsewhere (Lin & Hsu §4.1-§4.3).
  void leave_group(AgentId a);
  /// leave_group for an offer of its own (priority's and feasible's when-help), which
  /// `nested-leave=forbidden` marks.
  void leave_voluntarily(AgentId a);
  void send_will_help(AgentId a, AgentId requester, ObjectId o, bool from_waiting);
  /// The will-help itself, answering (and dropping) `a`'s queued help for `o`.
  void send_offer(AgentId a, AgentId requester, ObjectId o, bool from_waiting);
  /// Agent `a` arrives at `o`: it waits there, or the group is complete and moves.
  void join_group(AgentId a, ObjectId o, bool done);
  /// Theorem 1's monitor: one more time unit in (I-)WAITING. False once saturated.
  bool count_waiting(AgentId a);
  bool search(AgentId a);
  /// `travel-slack`: whether `a` spends this unit of its leg without moving (a choice).
  bool linger(AgentId a);
  bool travel_to_help(AgentId a);
  bool travel_back(AgentId a);
  void find(AgentId a, ObjectId o);
  void accept_partner(AgentId finder, const Envelope& offer);
  void reject(AgentId finder, const Envelope& offer);
  void hold_help(AgentId a, ObjectId o);
  void drop_help(AgentId a, ObjectId o);
  /// Records a message that the receiver's state has no transition for.
  void unexpected(const Envelope& e);

  const World& world_;
  const StrategyTable& strategies_;
  WorldState& s_;
  Chooser& chooser_;
  StepLog* log_;
  const Readings& readings_;
  bool buffer_ = false;
  bool scheme_off_ = false;  ///< The oracle's probes: steps without the waiting scheme's part.
  MessageTally* tally_ = nullptr;
  std::vector<Envelope> outbox_;
  std::vector<int> queued_;  ///< Messages in flight to each agent, counted on first send.
  mutable std::vector<HelpRequest> found_;  ///< Backs LocalView::found_large (view_of).
};

/// An object's priority (Lin & Hsu §4.2) from its scenario facts.
[[nodiscard]] inline ObjectPriority priority_of(const World& world, ObjectId o) {
  return object_priority(world.object(o).at, world.object(o).to);
}

/// What agent `a` sees of itself: the only input its strategies get (Lin & Hsu §3).
[[nodiscard]] LocalView local_view(const World& world, const Readings& readings,
                                   const WorldState& s, AgentId a);

/// Inserts `e` into `in_flight` after every message with the same or a smaller (to, from).
void enqueue(std::vector<Envelope>& in_flight, const Envelope& e);

}  // namespace sortcheck::model
