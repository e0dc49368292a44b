#include "properties/timed.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

#include "model/strategies/feasible_sequence.hpp"
#include "properties/deadlock.hpp"

namespace sortcheck::properties {

using model::MessageKind;

namespace {

/// The timed claims read the monitors, which only a model built for them keeps
/// (ModelOptions::monitors; config::configure sets it when one is selected). Without them a
/// claim has nothing to read: a defect of the caller, reported as one, never a verdict.
void require_monitors(const WorldState& s, std::string_view claim) {
  if (!s.monitors.on())
    throw std::logic_error(std::string(claim) +
                           " reads the timed claims' monitors, and the model was built "
                           "without them (ModelOptions::monitors)");
}

}  // namespace

bool all_blocked(const WorldState& s) {
  const auto detection_only = [](const model::Envelope& e) {
    return e.kind == MessageKind::Blocked || e.kind == MessageKind::IsBlocked ||
           e.kind == MessageKind::NotBlocked;
  };
  return task_unfinished(s) &&
         std::all_of(s.agents.begin(), s.agents.end(),
                     [](const model::AgentState& a) { return is_waiting(a.phase); }) &&
         std::all_of(s.in_flight.begin(), s.in_flight.end(), detection_only);
}

bool fact1(const ObjectSortingModel& m, const WorldState& s) {
  require_monitors(s, "fact1");
  if (!is_paper_deadlock(s)) return true;
  int batch = -1;
  for (const model::AgentState& a : s.agents) {
    if (m.world().object(a.object).agents <= 1) return false;  // A small object in W.
    const int found = s.monitors.found_batch[a.object];
    if (batch >= 0 && found != batch) return false;  // Found in different time units.
    batch = found;
  }
  return true;
}

bool fact1_concurrent(const ObjectSortingModel& m, const WorldState& s) {
  require_monitors(s, "fact1_concurrent");
  if (!s.monitors.tracks_happens_before())
    throw std::logic_error(
        "fact1_concurrent reads the happens-before monitor, kept under async "
        "with at most 64 objects");
  if (!is_paper_deadlock(s)) return true;
  std::uint64_t waited_on = 0;
  for (const model::AgentState& a : s.agents) {
    if (m.world().object(a.object).agents <= 1) return false;  // A small object in W.
    waited_on |= std::uint64_t{1} << a.object;
  }
  // One help answered before another object of W was found: the finds were ordered.
  for (const model::AgentState& a : s.agents)
    if ((s.monitors.answered_at_find[a.object] & waited_on) != 0) return false;
  return true;
}

bool lemma1(const ObjectSortingModel& m, const WorldState& s) {
  require_monitors(s, "lemma1");
  const auto& mon = s.monitors;
  for (std::size_t b = 0; b < mon.w_size.size(); ++b)
    if (mon.w_size[b] > 0 && mon.w_steady[b] >= static_cast<std::uint32_t>(2 * m.world().mtt())) return all_blocked(s);
  return true;
}

bool theorem1(const ObjectSortingModel& m, const WorldState& s) {
  require_monitors(s, "theorem1");
  (void)m;
  // Evaluated when an agent's wait reaches 2(N-1)MTT: the moment the theorem speaks of and
  // detection acts on. Afterwards the scheme may already be breaking the deadlock.
  const bool reached = std::any_of(s.monitors.reached.begin(), s.monitors.reached.end(),
                                   [](std::uint8_t r) { return r != 0; });
  return !reached || all_blocked(s);
}

bool theorem2(const ObjectSortingModel& m, const WorldState& s) {
  if (!is_paper_deadlock(s)) return true;
  std::vector<model::ConcurrentObject> found;
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    const bool waited_on =
        std::any_of(s.agents.begin(), s.agents.end(), [&](const auto& a) { return a.object == o; });
    if (!waited_on) continue;
    const auto id = static_cast<model::ObjectId>(o);
    found.push_back({id, m.world().finder(id), m.world().object(id).agents});
  }
  return !model::find_feasible_sequence(found, m.world().agent_count()).feasible;
}

}  // namespace sortcheck::properties
