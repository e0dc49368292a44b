#pragma once
/// Printing states, actions and messages in the paper's vocabulary.

#include <string>

#include "model/action.hpp"
#include "model/names.hpp"
#include "model/object_sorting_model.hpp"

namespace sortcheck::model {

/// "help(o1)", "will-help(o1) from (1,1)", "sub-fin".
[[nodiscard]] std::string message_text(const Envelope& e);
/// "tick", "deliver help(o1) r1->r3", "step r3", "carry o1"; choices appended as "[0,1]".
[[nodiscard]] std::string action_text(const ObjectSortingModel& m, const WorldState& s,
                                      const Action& a);
/// "r1 WAITING at (1,0) with o1 (1 of 2 partners)".
[[nodiscard]] std::string agent_text(const ObjectSortingModel& m, const WorldState& s, AgentId a);
/// "o1 (n=3) waiting at (1,0): 2 of 3 agents there (r1, r3)".
[[nodiscard]] std::string object_text(const ObjectSortingModel& m, const WorldState& s, ObjectId o);

}  // namespace sortcheck::model
