#pragma once
/// Deadlock, in the paper's sense and in the general sense.

#include "model/object_sorting_model.hpp"

namespace sortcheck::properties {

using model::ObjectSortingModel;
using model::WorldState;

/// Some object is not yet at its destination.
[[nodiscard]] bool task_unfinished(const WorldState& s);

/// Lin & Hsu §3 strategy 5 and §4: "all the agents are in WAITING or I-WAITING state",
/// read as: the task is unfinished, every agent is in (I-)WAITING, and no message is in
/// flight (protocol.md §4).
[[nodiscard]] bool is_paper_deadlock(const WorldState& s);

/// The property: no reachable state is a paper deadlock.
[[nodiscard]] bool no_paper_deadlock(const ObjectSortingModel& m, const WorldState& s);

}  // namespace sortcheck::properties
