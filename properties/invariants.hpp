#pragma once
/// Safety invariants of the protocol (protocol.md §4, "Safety"), each a predicate over
/// one state.

#include "model/object_sorting_model.hpp"

namespace sortcheck::properties {

using model::ObjectSortingModel;
using model::WorldState;

/// Lin & Hsu §2: "An object o_i can be moved only if there are at least n_i agents
/// available to move it." Every carried object has exactly n_i agents in (I-)MOVING with
/// it, all on its cell.
[[nodiscard]] bool group_complete_to_move(const ObjectSortingModel& m, const WorldState& s);

/// No agent is in two groups, and no group is over-full: the agents committed to an
/// object (its finder, accepted helpers on the way, waiting or carrying) never exceed n_i,
/// and a waiting finder has accepted at most n_i - 1 partners (Lin & Hsu §3, strategy 4).
[[nodiscard]] bool groups_within_need(const ObjectSortingModel& m, const WorldState& s);

/// Agents in (I-)WAITING or (I-)MOVING are on their object's cell.
[[nodiscard]] bool group_members_at_object(const ObjectSortingModel& m, const WorldState& s);

/// No message is lost: an agent in S-/R-/I-REPLY has exactly one open exchange, its
/// will-help in flight or the accept/reject answering it.
[[nodiscard]] bool reply_exchange_open(const ObjectSortingModel& m, const WorldState& s);

/// Channels stay within their bound: no send found its receiver's inbox full.
[[nodiscard]] bool channels_within_bound(const ObjectSortingModel& m, const WorldState& s);

/// Every delivered message had a transition in the receiver's state (an accept or reject
/// reaches only an agent awaiting it).
[[nodiscard]] bool protocol_consistent(const ObjectSortingModel& m, const WorldState& s);

}  // namespace sortcheck::properties
