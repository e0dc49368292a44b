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
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    if (s.objects[o].status != ObjectStatus::Carried) continue;
    const auto carriers = std::count_if(s.agents.begin(), s.agents.end(), [&](const AgentState& a) {
      return is_moving(a.phase) && a.object == o && a.pos == s.objects[o].pos;
    });
    if (carriers != m.world().object(static_cast<model::ObjectId>(o)).agents) return false;
  }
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
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const AgentState& a = s.agents[i];
    // A REPLY agent's exchange, or (`leave=when-accepted`) a waiting agent's open offer.
    if (!is_reply(a.phase) && a.offered == no_object) continue;
    const model::ObjectId object = is_reply(a.phase) ? a.object : a.offered;
    const auto open = std::count_if(s.in_flight.begin(), s.in_flight.end(), [&](const Envelope& e) {
      const bool offer = e.from == i && e.kind == MessageKind::WillHelp;
      const bool answer =
          e.to == i && (e.kind == MessageKind::Accept || e.kind == MessageKind::Reject);
      return (offer || answer) && e.object == object;
    });
    if (open != 1) return false;
  }
  return true;
}

bool channels_within_bound(const ObjectSortingModel&, const WorldState& s) { return !s.overflow; }

bool protocol_consistent(const ObjectSortingModel&, const WorldState& s) {
  return !s.protocol_error;
}

}  // namespace sortcheck::properties
