/// Deadlock detection (Lin & Hsu §4.1) as the `detection` set's waiting scheme: the timeout
/// of Theorem 1 or the is-blocked probes, the blocked round, and the recovery of §3
/// strategy 5. docs/model.md "Deadlock detection".

#include "model/strategies/detection.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "model/names.hpp"
#include "model/scheme_context.hpp"

namespace sortcheck::model {

namespace {

constexpr std::string_view detection_readings[] = {"detection", "timer", "recovery"};

void clear(SchemeState& me) { me = {}; }

void resolve(SchemeContext& engine, AgentId a) {
  // Lin & Hsu §3 strategy 5: "The lower priority agents will help the highest priority
  // agent", the finder of the highest-priority object any waiting agent named.
  AgentState& me = engine.agent(a);
  const ObjectId target = me.scheme.best;
  clear(me.scheme);
  engine.restart_wait_clock(a);  // Its waiting restarts (Theorem 1's clock).
  if (target == me.object) {
    engine.note(a, [&] {
      return fmt::format("{} has the highest priority: keeps waiting", object_name(target));
    });
    return;
  }
  if (engine.readings().recovery == Recovery::FinderOnly && engine.world().finder(me.object) != a) {
    // `recovery=finder-only`: a helper keeps its place; only the finders leave.
    engine.note(a, [&] {
      return fmt::format("{} has the highest priority; a helper, keeps waiting",
                         object_name(target));
    });
    return;
  }
  const AgentId requester = engine.world().finder(target);
  engine.note(a, [&] {
    return fmt::format("{} has the highest priority: helps {}", object_name(target),
                       agent_name(requester));
  });
  engine.leave_to_help(a, requester, target);
}

void declare(SchemeContext& engine, AgentId a) {
  AgentState& me = engine.agent(a);
  const World& world = engine.world();
  me.scheme.detect |= kDetected;
  if (me.scheme.best == no_object ||
      priority_of(world, me.object) < priority_of(world, me.scheme.best))
    me.scheme.best = me.object;
  engine.note(a, [&] {
    return fmt::format("deadlock detected, broadcasts blocked({})", object_name(me.object));
  });
  engine.broadcast(a, MessageKind::Blocked, me.object);
  if (me.scheme.heard + 1 >= world.agent_count()) resolve(engine, a);
}

bool may_wait(const SchemeState& me) { return (me.detect & kDetected) == 0; }

bool on_waiting(SchemeContext& engine, AgentId a) {
  AgentState& me = engine.agent(a);
  const Readings& readings = engine.readings();
  if (!may_wait(me.scheme)) return false;  // Awaits the others' blocked messages.
  if (readings.detection == DetectionMode::Ideal) {
    // An oracle, not the protocol: the deadlock is declared the moment it exists.
    if (!engine.only_scheme_can_act()) return false;
    engine.note(a, "detection (ideal oracle): no other action is enabled anywhere");
    declare(engine, a);
    return true;
  }
  if (readings.detection == DetectionMode::Timeout) {
    // Theorem 1: waiting 2(N-1)MTT time units means deadlock.
    const std::uint32_t limit = engine.world().deadlock_timeout();
    if (readings.timer == Timer::AnyStep) {
      // Its counting steps collapsed: the clock runs out now (docs/reduction.md).
      engine.note(a, "detection: the clock may run out at any waiting step");
      declare(engine, a);
      return true;
    }
    if (me.scheme.waited < limit) ++me.scheme.waited;
    engine.note(a, [&] {
      return fmt::format("detection: waited {} of {} time units", me.scheme.waited, limit);
    });
    if (me.scheme.waited >= limit) declare(engine, a);
    return true;
  }
  // The improved scheme: is-blocked every 2MTT; a period without not-blocked is deadlock.
  const auto period = static_cast<std::uint32_t>(std::max(1, 2 * engine.world().mtt()));
  if (readings.timer == Timer::Counted && ++me.scheme.waited < period) {
    engine.note(a, [&] {
      return fmt::format("detection: waited {} of {} time units to the next probe",
                         me.scheme.waited, period);
    });
    return true;
  }
  me.scheme.waited = 0;
  if ((me.scheme.detect & kProbing) != 0 && (me.scheme.detect & kAnswered) == 0) {
    declare(engine, a);
    return true;
  }
  me.scheme.detect = kProbing;
  engine.note(a, "waited 2MTT, broadcasts is-blocked");
  engine.broadcast(a, MessageKind::IsBlocked, no_object);
  return true;
}

void on_message(SchemeContext& engine, const Envelope& e) {
  AgentState& me = engine.agent(e.to);
  const World& world = engine.world();
  switch (e.kind) {
    case MessageKind::Blocked:
      // Lin & Hsu §3 strategy 5: the waiting agents exchange their states. One that no
      // longer waits ignores it (docs/model.md "Deadlock detection").
      if (!is_waiting(me.phase)) break;
      ++me.scheme.heard;
      if (me.scheme.best == no_object ||
          priority_of(world, e.object) < priority_of(world, me.scheme.best))
        me.scheme.best = e.object;
      if (may_wait(me.scheme))
        declare(engine, e.to);  // Another's detection proves the deadlock (Theorem 1).
      else if (me.scheme.heard + 1 >= world.agent_count())
        resolve(engine, e.to);
      break;
    case MessageKind::IsBlocked:
      // Lin & Hsu §4.1: "the other agents not in (I-)WAITING reply with not-blocked".
      if (!is_waiting(me.phase) && me.phase != Phase::Finish)
        engine.send({.to = e.from, .from = e.to, .kind = MessageKind::NotBlocked});
      break;
    case MessageKind::NotBlocked:
      if (is_waiting(me.phase) && (me.scheme.detect & kProbing) != 0) me.scheme.detect |= kAnswered;
      break;
    default: break;  // Not a detection message: the engine's (Engine::receive).
  }
}

}  // namespace

const WaitingScheme detection_scheme{.readings = detection_readings,
                                     .may_wait = may_wait,
                                     .on_waiting = on_waiting,
                                     .on_message = on_message,
                                     .on_stop_waiting = clear,
                                     .unbounded_messages = true};

}  // namespace sortcheck::model
