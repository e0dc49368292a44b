#pragma once
/// `sortcheck figure1`: the agent state diagram (Lin & Hsu's Figure 1, reconstructed) drawn
/// from what the model does: every change of an agent's state in the explored spaces,
/// labelled with what caused it and what it sent. Being read off the model, it cannot
/// drift from it.

#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "config/run_config.hpp"

namespace sortcheck::cli {

/// The diagram of every configuration's state space, explored whole (each at most
/// `max_states` states; more is refused with UsageError), as Graphviz DOT.
[[nodiscard]] std::string figure1_dot(std::span<const config::RunConfig> configs,
                                      std::uint64_t max_states);

/// `sortcheck figure1 SCENARIO...`: each scenario under each named set and semantics.
struct Figure1Request {
  std::vector<std::string> scenarios;
  std::string strategy = "all";    ///< A set's name, or all.
  std::string semantics = "both";  ///< sync, async, or both.
  std::uint64_t max_states = 200'000;
};

/// Prints the diagram as DOT; exit 2 for bad input or a space over the bound.
[[nodiscard]] int run_figure1(const Figure1Request& request, std::ostream& out, std::ostream& err);

}  // namespace sortcheck::cli
