/// The engine's part in the deadlock-handling schemes (Lin & Hsu §4): a waiting agent that
/// leaves its group, and the oracle `detection=ideal` asks. Detection itself is the
/// `detection` set's waiting scheme (model/strategies/detection.cpp).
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

// ---- the ideal detector's oracle (docs/reduction.md "The ideal detector") -----------

bool Engine::only_scheme_can_act(const World& world, const StrategyTable& strategies,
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
    engine.scheme_off_ = true;
    if (engine.step(agent)) return false;
  }
  return true;
}

}  // namespace sortcheck::model
