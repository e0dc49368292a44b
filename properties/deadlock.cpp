#include "properties/deadlock.hpp"

#include <algorithm>

namespace sortcheck::properties {

bool task_unfinished(const WorldState& s) {
  return std::any_of(s.objects.begin(), s.objects.end(), [](const model::ObjectState& o) {
    return o.status != model::ObjectStatus::Delivered;
  });
}

bool is_paper_deadlock(const WorldState& s) {
  return task_unfinished(s) && s.in_flight.empty() &&
         std::all_of(s.agents.begin(), s.agents.end(),
                     [](const model::AgentState& a) { return is_waiting(a.phase); });
}

bool no_paper_deadlock(const ObjectSortingModel&, const WorldState& s) {
  return !is_paper_deadlock(s);
}

}  // namespace sortcheck::properties
