#pragma once
/// The paper's timed claims (Lin & Hsu §4, §4.1), read over the bounded history in
/// WorldState::monitors (docs/model.md "Timed claims"). Each requires the model to be
/// built with ModelOptions::monitors.

#include "model/object_sorting_model.hpp"

namespace sortcheck::properties {

using model::ObjectSortingModel;
using model::WorldState;

/// Every agent in (I-)WAITING, the task unfinished, and no message in flight but the
/// detection scheme's own (blocked, is-blocked, not-blocked), which react to the deadlock.
[[nodiscard]] bool all_blocked(const WorldState& s);

/// Fact 1 (Lin & Hsu §4): in every paper deadlock, the objects agents wait on are large
/// and were all found in the same time unit.
[[nodiscard]] bool fact1(const ObjectSortingModel& m, const WorldState& s);

/// Fact 1's happens-before form, for async, where no time unit is shared: in every paper
/// deadlock the objects agents wait on are large and were found concurrently: no agent
/// answered the help for one of them before another was found (docs/model.md "Fact 1
/// under async").
[[nodiscard]] bool fact1_concurrent(const ObjectSortingModel& m, const WorldState& s);

/// Lemma 1 (Lin & Hsu §4.1): for the objects L_t found in one time unit, if |W_{t,u}| > 0
/// has not fallen for 2MTT time units, the system is deadlocked.
[[nodiscard]] bool lemma1(const ObjectSortingModel& m, const WorldState& s);

/// Theorem 1 (Lin & Hsu §4.1): if an agent has stayed in (I-)WAITING for 2(N-1)MTT time
/// units, the system is deadlocked.
[[nodiscard]] bool theorem1(const ObjectSortingModel& m, const WorldState& s);

/// Theorem 2 (Lin & Hsu §4.3): a deadlock caused by L can be avoided if L has a feasible
/// sequence; read as: no paper deadlock whose waited-on objects L admit one. Needs no
/// monitor. Meant for `feasible`; under `base` the §4 example violates it.
[[nodiscard]] bool theorem2(const ObjectSortingModel& m, const WorldState& s);

}  // namespace sortcheck::properties
