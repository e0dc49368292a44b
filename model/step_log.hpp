#pragma once
/// What happened inside one action, per agent, for readable traces. Exploration runs
/// without a log; traces re-run each action with one.

#include <string>
#include <vector>

#include "model/message.hpp"
#include "model/phase.hpp"

namespace sortcheck::model {

struct AgentLog {
  std::vector<Envelope> received;
  std::vector<Envelope> sent;
  std::vector<Phase> phases;       ///< Every state entered, in order.
  std::vector<std::string> notes;  ///< "search: found o1 (n=3)", "select-help: ..."
  std::string module;              ///< The module that acted last: search/motion/communication.
};

struct StepLog {
  std::vector<AgentLog> agents;
  std::vector<std::string> events;  ///< Happenings not owned by one agent (deliveries).
};

/// Resolves a nondeterministic choice among `n > 1` options.
class Chooser {
 public:
  virtual ~Chooser() = default;
  [[nodiscard]] virtual std::size_t choose(std::size_t n) = 0;
};

}  // namespace sortcheck::model
