#pragma once
/// The paper's names for agents, objects and cells: r1, o1, (x,y).

#include <fmt/format.h>

#include <string>

#include "model/geometry.hpp"
#include "model/message.hpp"

namespace sortcheck::model {

[[nodiscard]] inline std::string agent_name(AgentId a) { return fmt::format("r{}", a + 1); }
[[nodiscard]] inline std::string object_name(ObjectId o) { return fmt::format("o{}", o + 1); }
[[nodiscard]] inline std::string cell_name(Cell c) { return fmt::format("({},{})", c.x, c.y); }

}  // namespace sortcheck::model
