#include "cli/graph_file.hpp"

#include <fmt/format.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphviz.hpp>
#include <map>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "checker/path.hpp"
#include "model/format.hpp"
#include "model/names.hpp"

namespace sortcheck::cli {

namespace {

using Bytes = std::vector<std::uint8_t>;

/// DOT's quoted strings: `"` and `\` escaped; "\n" (already escaped) is a line break.
[[nodiscard]] std::string dot_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"')
      out += "\\\"";
    else
      out += c;
  }
  return out;
}

[[nodiscard]] std::string envelope_text(const model::Envelope& e) {
  return fmt::format("{} {}->{}", model::message_text(e), model::agent_name(e.from),
                     model::agent_name(e.to));
}

/// Every agent, every object, the messages in flight and the queued helps: two states that
/// differ anywhere get different labels.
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
    label += fmt::format("o{} {}\\n", o + 1, status[static_cast<int>(s.objects[o].status)]);
  for (const auto& e : s.in_flight) label += "in flight: " + envelope_text(e) + "\\n";
  for (const auto& h : s.held)
    label += fmt::format("{} holds help {}\\n", model::agent_name(h.agent),
                         model::object_name(h.object));
  if (label.ends_with("\\n")) label.resize(label.size() - 2);
  return dot_escaped(label);
}

[[nodiscard]] Bytes bytes_of(const model::ObjectSortingModel& m, const model::WorldState& s) {
  Bytes bytes;
  m.encode(s, bytes);
  return bytes;
}

struct Arc {
  std::string label;
  bool on_path = false;
};
using Digraph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, Arc>;

/// The label of the arc from `from` to `to`: the actions that lead there ("; " between them).
[[nodiscard]] std::string arc_label(const model::ObjectSortingModel& m,
                                    const model::WorldState& from, const model::WorldState& to) {
  std::string label;
  m.for_each_successor(from, [&](const model::Action& a, const model::WorldState& next) {
    if (next == to) label += (label.empty() ? "" : "; ") + model::action_text(m, from, a);
  });
  return dot_escaped(label);
}

void write(const model::ObjectSortingModel& m, const Digraph& g,
           const std::vector<model::WorldState>& states, const std::set<Bytes>& on_path,
           const std::set<std::size_t>& faint, std::ostream& out) {
  std::vector<model::WorldState> starts;
  m.init_states(starts);
  boost::write_graphviz(
      out, g,
      [&](std::ostream& os, std::size_t v) {
        std::string attrs = fmt::format("label=\"{}\"", label_of(states[v]));
        if (std::find(starts.begin(), starts.end(), states[v]) != starts.end())
          attrs += ",shape=box";
        if (m.is_valid_end(states[v])) attrs += ",peripheries=2";
        if (on_path.count(bytes_of(m, states[v])) != 0) attrs += ",color=red,fontcolor=red";
        if (faint.count(v) != 0) attrs += ",color=gray,fontcolor=gray";
        os << "[" << attrs << "]";
      },
      [&](std::ostream& os, const Digraph::edge_descriptor& e) {
        os << "[label=\"" << g[e].label << "\"" << (g[e].on_path ? ",color=red,fontcolor=red" : "")
           << "]";
      });
}

}  // namespace

void write_dot(const model::ObjectSortingModel& m, const checker::Graph& graph,
               const checker::Path<model::ObjectSortingModel>* counterexample, std::ostream& out) {
  Digraph g(graph.states.size());
  std::vector<model::WorldState> states(graph.states.size());
  for (std::size_t i = 0; i < states.size(); ++i) m.decode_into(graph.states[i], states[i]);
  std::set<Bytes> on_path;
  std::set<std::pair<Bytes, Bytes>> path_arcs;
  if (counterexample != nullptr)
    for (std::size_t i = 0; i < counterexample->states.size(); ++i) {
      on_path.insert(bytes_of(m, counterexample->states[i]));
      if (i > 0)
        path_arcs.insert(
            {bytes_of(m, counterexample->states[i - 1]), bytes_of(m, counterexample->states[i])});
    }
  for (const auto& arc : graph.arcs)
    boost::add_edge(arc.from, arc.to,
                    Arc{arc_label(m, states[arc.from], states[arc.to]),
                        path_arcs.count({graph.states[arc.from], graph.states[arc.to]}) != 0},
                    g);
  write(m, g, states, on_path, {}, out);
}

void write_path_dot(const model::ObjectSortingModel& m,
                    const checker::Path<model::ObjectSortingModel>& path, std::ostream& out) {
  std::vector<model::WorldState> states;
  std::map<Bytes, std::size_t> id;  // By encoding: one node per distinct state.
  auto node = [&](const model::WorldState& s) {
    const auto [it, added] = id.emplace(bytes_of(m, s), states.size());
    if (added) states.push_back(s);
    return it->second;
  };
  std::set<Bytes> on_path;
  for (const auto& s : path.states) {
    (void)node(s);
    on_path.insert(bytes_of(m, s));
  }
  std::vector<std::tuple<std::size_t, std::size_t, Arc>> arcs;
  std::set<std::size_t> faint;
  for (std::size_t i = 0; i < path.states.size(); ++i) {
    const auto& s = path.states[i];
    const std::size_t from = node(s);
    std::map<std::size_t, std::string> labels;  // Successor -> the actions leading there.
    m.for_each_successor(s, [&](const model::Action& a, const model::WorldState& next) {
      auto& label = labels[node(next)];
      label += (label.empty() ? "" : "; ") + model::action_text(m, s, a);
    });
    const std::size_t next_on_path = i + 1 < path.states.size() ? node(path.states[i + 1]) : from;
    for (const auto& [to, label] : labels) {
      if (to == from) continue;  // Self-loops say nothing here.
      const bool on = i + 1 < path.states.size() && to == next_on_path;
      if (!on && on_path.count(bytes_of(m, states[to])) == 0) faint.insert(to);
      arcs.emplace_back(from, to, Arc{dot_escaped(label), on});
    }
  }
  Digraph g(states.size());
  for (auto& [from, to, arc] : arcs) boost::add_edge(from, to, arc, g);
  write(m, g, states, on_path, faint, out);
}

}  // namespace sortcheck::cli
