#include "properties/invariants.hpp"

#include <algorithm>
#include <vector>

namespace sortcheck::properties {

using model::AgentState;
using model::Envelope;
using model::MessageKind;
using model::no_object;
using model::ObjectStatus;

bool group_complete_to_move(const ObjectSortingModel& m, const WorldState& s) {
  // One pass over the agents, not one per object: random runs check this every step.
  thread_local std::vector<int> carriers;
  carriers.assign(s.objects.size(), 0);
  for (const AgentState& a : s.agents)
    if (is_moving(a.phase) && a.object < s.objects.size() && a.pos == s.objects[a.object].pos)
      ++carriers[a.object];
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    if (s.objects[o].status == ObjectStatus::Carried &&
        carriers[o] != m.world().object(static_cast<model::ObjectId>(o)).agents)
      return false;
  return true;
}

bool groups_within_need(const ObjectSortingModel& m, const WorldState& s) {
  std::vector<int> committed(s.objects.size(), 0);
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const AgentState& a = s.agents[i];
    // Partners belong to the object it found: the one it is with, or the one it left.
    const bool found_current = a.object != no_object && m.world().finder(a.object) == i;
    const model::ObjectId found = a.own != no_object ? a.own : found_current ? a.object : no_object;
    if (found == no_object ? a.partners != 0 : a.partners >= m.world().object(found).agents)
      return false;
    if (a.object == no_object) continue;
    if (is_waiting(a.phase) || is_moving(a.phase) || is_helping(a.phase)) ++committed[a.object];
  }
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    if (committed[o] > m.world().object(static_cast<model::ObjectId>(o)).agents) return false;
  return true;
}

bool group_members_at_object(const ObjectSortingModel&, const WorldState& s) {
  return std::all_of(s.agents.begin(), s.agents.end(), [&](const AgentState& a) {
    if (!is_waiting(a.phase) && !is_moving(a.phase)) return true;
    return a.object < s.objects.size() && s.objects[a.object].pos == a.pos;
  });
}

bool reply_exchange_open(const ObjectSortingModel&, const WorldState& s) {
  // A REPLY agent's exchange, or (`leave=when-accepted`) a waiting agent's open offer.
  const auto open_exchange = [&](std::size_t i) {
    return is_reply(s.agents[i].phase) || s.agents[i].offered != no_object;
  };
  const auto object_of = [&](std::size_t i) {
    return is_reply(s.agents[i].phase) ? s.agents[i].object : s.agents[i].offered;
  };
  // Per agent, its exchange's messages in flight (its offer, or the answer to it): one
  // pass over the channels, as random runs check this every step.
  thread_local std::vector<int> open;
  open.assign(s.agents.size(), 0);
  for (const Envelope& e : s.in_flight) {
    if (e.kind == MessageKind::WillHelp && open_exchange(e.from) && e.object == object_of(e.from))
      ++open[e.from];
    else if ((e.kind == MessageKind::Accept || e.kind == MessageKind::Reject) &&
             open_exchange(e.to) && e.object == object_of(e.to))
      ++open[e.to];
  }
  for (std::size_t i = 0; i < s.agents.size(); ++i)
    if (open_exchange(i) && open[i] != 1) return false;
  return true;
}

bool channels_within_bound(const ObjectSortingModel&, const WorldState& s) { return !s.overflow; }

bool protocol_consistent(const ObjectSortingModel&, const WorldState& s) {
  return !s.protocol_error;
}

}  // namespace sortcheck::properties
