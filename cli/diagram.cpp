#include "cli/diagram.hpp"

#include <fmt/format.h>

#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "checker/explorer.hpp"
#include "cli/commands.hpp"
#include "config/scenario_file.hpp"
#include "model/format.hpp"
#include "model/strategies/registry.hpp"

namespace sortcheck::cli {

namespace {

using model::Phase;

/// An edge of the diagram: from, to, and its label "cause / sends".
using Edge = std::tuple<Phase, Phase, std::string>;

/// What made an agent enter `to` in this step: the messages it received, else the module
/// that acted; then what it sent.
[[nodiscard]] std::string cause(const model::AgentLog& log, Phase to) {
  std::set<std::string> in, out;
  for (const auto& e : log.received) in.emplace(model::paper_name(e.kind));
  for (const auto& e : log.sent) out.emplace(model::paper_name(e.kind));
  // No message and no module named: into (I-)MOVING, another agent's arrival completed its
  // group; else its own arrival.
  std::string label = !in.empty()          ? fmt::format("{}", fmt::join(in, ", "))
                      : !log.module.empty() ? log.module
                      : model::is_moving(to) ? std::string("group complete")
                                             : std::string("motion");
  if (!out.empty()) label += fmt::format(" / {}", fmt::join(out, ", "));
  return label;
}

void collect(const config::RunConfig& c, std::uint64_t max_states, std::set<Edge>& edges) {
  const model::ObjectSortingModel m = c.build();
  checker::Graph graph{.max_states = max_states};
  checker::CheckOptions options{.max_states = max_states + 1, .graph = &graph};
  const auto result = checker::explore(m, std::span<const properties::Property>{}, options);
  if (result.verdict == checker::Verdict::Incomplete || graph.states.empty())
    throw UsageError(
        fmt::format("{}: more than {} states under {} {}; figure1 explores small spaces whole",
                    m.world().scenario().name, max_states, c.strategy.name,
                    config::semantics_name(c.model.semantics)));
  std::vector<model::Action> actions;
  for (const auto& arc : graph.arcs) {
    const model::WorldState from = m.decode(graph.states[arc.from]);
    const model::WorldState to = m.decode(graph.states[arc.to]);
    actions.clear();
    m.actions(from, actions);
    for (const model::Action& a : actions) {
      model::StepLog log;
      if (m.next_state_logged(from, a, log) != to) continue;
      for (std::size_t k = 0; k < log.agents.size(); ++k) {
        Phase at = from.agents[k].phase;
        for (const Phase p : log.agents[k].phases) {
          if (p != at) edges.emplace(at, p, cause(log.agents[k], p));
          at = p;
        }
      }
    }
  }
}

}  // namespace

std::string figure1_dot(std::span<const config::RunConfig> configs, std::uint64_t max_states) {
  std::set<Edge> edges;
  for (const config::RunConfig& c : configs) collect(c, max_states, edges);
  // Labels of one (from, to) pair on one arrow, one per line.
  std::map<std::pair<Phase, Phase>, std::vector<std::string>> arrows;
  for (const auto& [from, to, label] : edges) arrows[{from, to}].push_back(label);
  std::string out =
      "// Lin & Hsu Figure 1, as the model implements it: every change of an agent's state\n"
      "// in the explored spaces (sortcheck figure1), labelled \"cause / messages sent\".\n"
      "digraph figure1 {\n  rankdir=LR;\n  node [shape=box, style=rounded, fontname=Helvetica];\n"
      "  edge [fontname=Helvetica, fontsize=10];\n";
  std::set<Phase> nodes;
  for (const auto& [pair, labels] : arrows) {
    nodes.insert(pair.first);
    nodes.insert(pair.second);
  }
  for (const Phase p : nodes) out += fmt::format("  \"{}\";\n", model::paper_name(p));
  for (const auto& [pair, labels] : arrows)
    out += fmt::format("  \"{}\" -> \"{}\" [label=\"{}\"];\n", model::paper_name(pair.first),
                       model::paper_name(pair.second), fmt::join(labels, "\\n"));
  out += "}\n";
  return out;
}

int run_figure1(const Figure1Request& request, std::ostream& out, std::ostream& err) {
  return guarded_command(err, [&] {
    std::vector<config::RunConfig> configs;
    const std::vector<std::string> semantics =
        request.semantics == "both" ? std::vector<std::string>{"sync", "async"}
                                    : std::vector<std::string>{request.semantics};
    for (const std::string& file : request.scenarios) {
      const model::Scenario scenario = config::load_scenario(file);
      for (const auto& t : model::AllStrategySets::tables) {
        if (request.strategy != "all" && request.strategy != t.name) continue;
        for (const std::string& sem : semantics)
          configs.push_back(config::configure(
              scenario, {.strategy = std::string(t.name), .semantics = sem, .properties = "safety"}));
      }
    }
    if (configs.empty())
      throw UsageError("--strategy: unknown strategy '" + request.strategy + "'");
    out << figure1_dot(configs, request.max_states);
    return int{exit_holds};
  });
}

}  // namespace sortcheck::cli
