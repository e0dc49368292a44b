/// The engine's part in the deadlock-handling schemes (Lin & Hsu §4): a waiting agent that
/// leaves its group, and deadlock detection with its timeout, probes and blocked messages.
/// docs/model.md "Deadlock-handling schemes".

#include <fmt/format.h>

#include <algorithm>
#include <cassert>

#include "model/engine.hpp"
#include "model/names.hpp"
#include "model/thread_scratch.hpp"

namespace sortcheck::model {

namespace {

/// Resolves every choice inside an action by its first option.
class FirstChoice final : public Chooser {
 public:
  std::size_t choose(std::size_t) override { return 0; }
};

}  // namespace

// ---- leaving a group (Lin & Hsu §4.1-§4.3) ---------------------------------------------

void Engine::leave_group(AgentId a) {
  AgentState& me = s_.agents[a];
  const ObjectId o = me.object;
  assert(is_waiting(me.phase) && o != no_object);
  if (world_.finder(o) == a) {
    me.own = o;  // It comes back once free, and still gathers partners for it.
  } else {
    // The finder sees a partner leave its object, and o still needs help: the leaver
    // queues o's help again (docs/model.md "Leaving a group").
    AgentState& finder = s_.agents[world_.finder(o)];
    assert(finder.partners > 0);
    --finder.partners;
    hold_help(a, o);
  }
  me.object = no_object;
  note(a, "motion", [&] { return fmt::format("leaves the group at {}", object_name(o)); });
}

// ---- deadlock detection (Lin & Hsu §4.1) -----------------------------------------------

bool Engine::count_waiting(AgentId a) {
  if (!s_.monitors.on()) return false;
  // Theorem 1's threshold: beyond it the count changes no verdict.
  const std::uint32_t cap = world_.deadlock_timeout();
  std::uint32_t& waited = s_.monitors.waited[a];
  if (waited >= cap) return false;
  if (++waited == cap) s_.monitors.reached[a] = 1;
  return true;
}

void Engine::clear_detection(AgentId a) {
  AgentState& me = s_.agents[a];
  me.waited = 0;
  me.heard = 0;
  me.best = no_object;
  me.detect = 0;
}

bool Engine::only_detection_can_act(const World& world, const StrategyTable& strategies,
                                    const Readings& readings, const WorldState& s) {
  if (!s.in_flight.empty()) return false;  // A delivery can act.
  for (const ObjectState& o : s.objects)
    if (o.status == ObjectStatus::Carried) return false;  // A group moves.
  ThreadScratch<WorldState> probe;
  for (int b = 0; b < world.agent_count(); ++b) {
    const auto agent = static_cast<AgentId>(b);
    if (!may_step(world, strategies, readings, s, agent)) continue;
    copy_state(*probe, s);
    FirstChoice chooser;  // Whether it acts at all, not how: any choice will do.
    Engine engine(world, strategies, *probe, chooser, nullptr, readings);
    engine.detection_off_ = true;
    if (engine.step(agent)) return false;
  }
  return true;
}

bool Engine::wait(AgentId a) {
  AgentState& me = s_.agents[a];
  if ((me.detect & kDetected) != 0) return false;  // Awaits the others' blocked messages.
  if (readings_.detection == DetectionMode::Ideal) {
    // An oracle, not the protocol: the deadlock is declared the moment it exists.
    if (!only_detection_can_act(world_, strategies_, readings_, s_)) return false;
    note(a, "communication", "detection (ideal oracle): no other action is enabled anywhere");
    declare_deadlock(a);
    return true;
  }
  if (readings_.detection == DetectionMode::Timeout) {
    // Theorem 1: waiting 2(N-1)MTT time units means deadlock.
    const std::uint32_t limit = world_.deadlock_timeout();
    if (readings_.timer == Timer::AnyStep) {
      // Its counting steps collapsed: the clock runs out now (docs/reduction.md).
      note(a, "communication", "detection: the clock may run out at any waiting step");
      declare_deadlock(a);
      return true;
    }
    if (me.waited < limit) ++me.waited;
    note(a, "communication",
         [&] { return fmt::format("detection: waited {} of {} time units", me.waited, limit); });
    if (me.waited >= limit) declare_deadlock(a);
    return true;
  }
  // The improved scheme: is-blocked every 2MTT; a period without not-blocked is deadlock.
  const auto period = static_cast<std::uint32_t>(std::max(1, 2 * world_.mtt()));
  if (readings_.timer == Timer::Counted && ++me.waited < period) {
    note(a, "communication", [&] {
      return fmt::format("detection: waited {} of {} time units to the next probe", me.waited,
                         period);
    });
    return true;
  }
  me.waited = 0;
  if ((me.detect & kProbing) != 0 && (me.detect & kAnswered) == 0) {
    declare_deadlock(a);
    return true;
  }
  me.detect = kProbing;
  note(a, "communication", "waited 2MTT, broadcasts is-blocked");
  broadcast(a, MessageKind::IsBlocked, no_object);
  return true;
}

void Engine::declare_deadlock(AgentId a) {
  AgentState& me = s_.agents[a];
  me.detect |= kDetected;
  if (me.best == no_object || priority_of(world_, me.object) < priority_of(world_, me.best))
    me.best = me.object;
  note(a, "communication", [&] {
    return fmt::format("deadlock detected, broadcasts blocked({})", object_name(me.object));
  });
  broadcast(a, MessageKind::Blocked, me.object);
  if (me.heard + 1 >= world_.agent_count()) resolve_deadlock(a);
}

void Engine::resolve_deadlock(AgentId a) {
  // Lin & Hsu §3 strategy 5: "The lower priority agents will help the highest priority
  // agent", the finder of the highest-priority object any waiting agent named.
  AgentState& me = s_.agents[a];
  const ObjectId target = me.best;
  clear_detection(a);
  if (s_.monitors.on()) s_.monitors.waited[a] = 0;  // Its waiting restarts (Theorem 1's clock).
  if (target == me.object) {
    note(a, "communication", [&] {
      return fmt::format("{} has the highest priority: keeps waiting", object_name(target));
    });
    return;
  }
  const AgentId requester = world_.finder(target);
  note(a, "communication", [&] {
    return fmt::format("{} has the highest priority: helps {}", object_name(target),
                       agent_name(requester));
  });
  leave_group(a);
  if (requester == a)
    enter(a, Phase::Returning);  // It found that object and left it: back to it.
  else
    send_will_help(a, requester, target, true);
}

}  // namespace sortcheck::model
