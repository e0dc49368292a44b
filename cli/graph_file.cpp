#include "cli/graph_file.hpp"

#include <fmt/format.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphviz.hpp>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "checker/path.hpp"
#include "model/names.hpp"

namespace sortcheck::cli {

namespace {

[[nodiscard]] std::string label_of(const model::WorldState& s) {
  std::string label;
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const auto& g = s.agents[a];
    label += fmt::format("r{} {} {}", a + 1, model::paper_name(g.phase), model::cell_name(g.pos));
    if (g.object != model::no_object) label += fmt::format(" o{}", g.object + 1);
    label += "\\n";
  }
  constexpr const char* status[] = {"unfound", "waiting", "carried", "delivered"};
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    label += fmt::format("o{} {}{}", o + 1, status[static_cast<int>(s.objects[o].status)],
                         o + 1 < s.objects.size() ? "\\n" : "");
  return label;
}

}  // namespace

void write_dot(const model::ObjectSortingModel& m, const checker::Graph& graph,
               const checker::Path<model::ObjectSortingModel>* counterexample, std::ostream& out) {
  using Digraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  Digraph g(graph.states.size());
  for (const auto& arc : graph.arcs) boost::add_edge(arc.from, arc.to, g);
  std::vector<model::WorldState> states(graph.states.size());
  for (std::size_t i = 0; i < states.size(); ++i) m.decode_into(graph.states[i], states[i]);
  // The counterexample's states, by their encodings.
  std::set<std::vector<std::uint8_t>> on_path;
  if (counterexample != nullptr)
    for (const auto& s : counterexample->states) {
      std::vector<std::uint8_t> bytes;
      m.encode(s, bytes);
      on_path.insert(std::move(bytes));
    }
  std::vector<bool> initial(states.size(), false);
  std::vector<model::WorldState> starts;
  m.init_states(starts);
  for (const auto& s : starts)
    for (std::size_t i = 0; i < states.size(); ++i)
      if (states[i] == s) initial[i] = true;
  boost::write_graphviz(out, g, [&](std::ostream& os, std::size_t v) {
    std::string attrs = fmt::format("label=\"{}\"", label_of(states[v]));
    if (initial[v]) attrs += ",shape=box";
    if (m.is_valid_end(states[v])) attrs += ",peripheries=2";
    if (on_path.count(graph.states[v]) != 0) attrs += ",color=red,fontcolor=red";
    os << "[" << attrs << "]";
  });
}

}  // namespace sortcheck::cli
