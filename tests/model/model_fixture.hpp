#pragma once
/// Builds small worlds and hand-made states for the model tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "config/scenario_file.hpp"
#include "model/object_sorting_model.hpp"
#include "model/strategies/registry.hpp"

namespace sortcheck::testing {

using namespace sortcheck::model;

/// Three agents, one column each of a 3x2 area; o1 (n=2) at (0,1), o2 (n=1) at (1,1).
inline constexpr const char* three_columns = R"(
name = "three-columns"
[area]
width = 3
height = 2
[[agent]]
subarea = [0, 0, 0, 1]
[[agent]]
subarea = [1, 0, 1, 1]
[[agent]]
subarea = [2, 0, 2, 1]
[[object]]
at = [0, 1]
to = [2, 0]
agents = 2
[[object]]
at = [1, 1]
to = [1, 0]
agents = 1
)";

[[nodiscard]] inline ObjectSortingModel make_model(const std::string& toml, Semantics semantics,
                                                   const std::string& strategy = "base",
                                                   int latency = 1, bool monitors = false) {
  return ObjectSortingModel(World(config::parse_scenario(toml, "test.toml")),
                            *find_strategy(strategy),
                            {.semantics = semantics, .latency = latency, .monitors = monitors});
}

[[nodiscard]] inline WorldState initial(const ObjectSortingModel& m) {
  std::vector<WorldState> out;
  m.init_states(out);
  return out.front();
}

/// Takes the async action `a`, which must be enabled in `s`, and returns the successor.
[[nodiscard]] inline WorldState take(const ObjectSortingModel& m, const WorldState& s,
                                     const Action& a) {
  std::vector<Action> enabled;
  m.actions(s, enabled);
  EXPECT_NE(std::find(enabled.begin(), enabled.end(), a), enabled.end()) << "action not enabled";
  return m.next_state(s, a);
}

[[nodiscard]] inline Action step(AgentId a) { return {.kind = ActionKind::Step, .agent = a}; }
[[nodiscard]] inline Action deliver(AgentId from, AgentId to) {
  return {.kind = ActionKind::Deliver, .agent = to, .peer = from};
}
[[nodiscard]] inline Action carry(ObjectId o) { return {.kind = ActionKind::Carry, .agent = o}; }

[[nodiscard]] inline bool step_enabled(const ObjectSortingModel& m, const WorldState& s,
                                       AgentId a) {
  std::vector<Action> enabled;
  m.actions(s, enabled);
  return std::find(enabled.begin(), enabled.end(), step(a)) != enabled.end();
}

[[nodiscard]] inline int messages(const WorldState& s, MessageKind k, AgentId from, AgentId to) {
  return static_cast<int>(std::count_if(
      s.in_flight.begin(), s.in_flight.end(),
      [&](const Envelope& e) { return e.kind == k && e.from == from && e.to == to; }));
}

}  // namespace sortcheck::testing
