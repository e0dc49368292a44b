#pragma once
/// `priority`: deadlock prevention by object priority (Lin & Hsu §4.2).

#include <algorithm>

#include "model/strategies/base.hpp"

namespace sortcheck::model {

struct Priority {
  static constexpr std::string_view name = "priority";
  static constexpr std::string_view summary =
      "Lin & Hsu §4.2: help the highest-priority object; partners not waiting first, then "
      "nearest; waiting agents help a higher-priority object";
  static constexpr DeadlockHandling handling = DeadlockHandling::Prevention;

  /// Lin & Hsu §4.2: "An agent in (I-)WAITING state also can offer help if it is not the
  /// agent having found the highest priority object"; select_help decides which. Under
  /// `priority-leave=finder-only` the sentence is read as speaking of finders alone.
  static bool when_help(const LocalView& me) {
    if (Base::when_help(me)) return true;
    return is_waiting(me.phase) &&
           (me.readings.priority_leave == PriorityLeave::AnyWaiting || me.finder);
  }

  /// Lin & Hsu §4.2: "An agent selects the agent having found the highest priority object."
  /// A waiting agent counts the object it waits at among those it knows of, so it leaves
  /// only for a strictly higher one (docs/model.md "Priority").
  static HelpChoice select_help(const LocalView& me, std::span<const HelpRequest> requests) {
    const auto best = std::min_element(
        requests.begin(), requests.end(),
        [](const HelpRequest& a, const HelpRequest& b) { return a.priority < b.priority; });
    if (best == requests.end()) return {{}, "highest priority"};
    if (is_waiting(me.phase) && !(best->priority < me.object_priority))
      return {{}, "waits at the highest priority it knows"};
    return {{static_cast<std::uint16_t>(best - requests.begin())}, "highest priority"};
  }

  /// Lin & Hsu §4.2: "first considering their states are not in (I-)WAITING, then shorter
  /// distance"; ties at the cut-off are all explored.
  static PartnerChoice select_partners(const LocalView&, std::span<const Offer> offers, int slots) {
    return {preferred_sets(offers, slots,
                           [](const Offer& o) { return (o.waiting ? 1 << 20 : 0) + o.distance; }),
            "not waiting, then nearest"};
  }
};
static_assert(StrategySet<Priority>);

}  // namespace sortcheck::model
