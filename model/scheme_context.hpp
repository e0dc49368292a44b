#pragma once
/// What a waiting scheme (model/strategies/waiting_scheme.hpp) may do to the world: read the
/// scenario, the readings and the agents, change its agent's own state, send, and leave a
/// group to help another, as Lin & Hsu §3 strategy 5 does after a detection. Nothing else of
/// the engine is open to it.

#include <string_view>
#include <utility>

#include "model/engine.hpp"

namespace sortcheck::model {

class SchemeContext {
 public:
  explicit SchemeContext(Engine& engine) : e_(engine) {}

  [[nodiscard]] const World& world() const { return e_.world_; }
  [[nodiscard]] const Readings& readings() const { return e_.readings_; }
  [[nodiscard]] AgentState& agent(AgentId a) { return e_.s_.agents[a]; }

  /// `detection=ideal`'s oracle: nothing but a scheme's own step can act anywhere.
  [[nodiscard]] bool only_scheme_can_act() const {
    return Engine::only_scheme_can_act(e_.world_, e_.strategies_, e_.readings_, e_.s_);
  }
  void send(const Envelope& e) { e_.send(e); }
  void broadcast(AgentId from, MessageKind kind, ObjectId object) {
    e_.broadcast(from, kind, object);
  }
  /// Agent `a` leaves its group and offers help to `requester` with `o`, the finder of `o`
  /// going back to it instead (Lin & Hsu §3 strategy 5).
  void leave_to_help(AgentId a, AgentId requester, ObjectId o) {
    e_.leave_group(a);
    if (requester == a)
      e_.enter(a, Phase::Returning);  // It found that object and left it: back to it.
    else
      e_.send_will_help(a, requester, o, true);
  }
  /// Theorem 1's clock restarts for `a` (its waiting restarts), where it is kept.
  void restart_wait_clock(AgentId a) {
    if (e_.s_.monitors.on()) e_.s_.monitors.waited[a] = 0;
  }
  /// Logs what `a`'s communication module did (a string, or a callable making one).
  template <class Text>
  void note(AgentId a, Text&& text) {
    e_.note(a, "communication", std::forward<Text>(text));
  }

 private:
  Engine& e_;
};

}  // namespace sortcheck::model
