#include "checker/termination.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/graph/strong_components.hpp>
#include <deque>

namespace sortcheck::checker {

namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS>;

/// Records every vertex the search discovers.
class Marker : public boost::default_bfs_visitor {
 public:
  explicit Marker(std::vector<bool>& seen) : seen_(&seen) {}
  template <class Vertex, class G>
  void discover_vertex(Vertex v, const G&) const {
    (*seen_)[v] = true;
  }

 private:
  std::vector<bool>* seen_;
};

/// The shortest path from `start` to the first state `goal` accepts, as action indices, and
/// that state; or nothing.
template <class Goal>
std::optional<std::pair<std::vector<std::uint32_t>, StateId>> path_to_first(
    StateId start, const std::vector<std::vector<const Edge*>>& out, Goal goal) {
  std::vector<const Edge*> via(out.size(), nullptr);
  std::vector<bool> seen(out.size(), false);
  std::deque<StateId> queue{start};
  seen[start] = true;
  while (!queue.empty()) {
    const StateId v = queue.front();
    queue.pop_front();
    if (goal(v)) {
      std::vector<std::uint32_t> path;
      for (StateId u = v; u != start; u = via[u]->from) path.push_back(via[u]->action);
      return std::pair{std::vector<std::uint32_t>(path.rbegin(), path.rend()), v};
    }
    for (const Edge* e : out[v]) {
      if (seen[e->to]) continue;
      seen[e->to] = true;
      via[e->to] = e;
      queue.push_back(e->to);
    }
  }
  return std::nullopt;
}

/// The shortest cycle from `start` back to itself, as action indices; empty if none. A
/// state that reaches `start` and is reached from it shares its component.
std::vector<std::uint32_t> cycle_through(StateId start,
                                         const std::vector<std::vector<const Edge*>>& out) {
  const Edge* back = nullptr;
  const auto to_start = [&](StateId v) {
    for (const Edge* e : out[v])
      if (e->to == start) back = e;
    return back != nullptr;
  };
  auto path = path_to_first(start, out, to_start);
  if (!path) return {};
  path->first.push_back(back->action);
  return std::move(path->first);
}

}  // namespace

std::size_t termination_memory_bytes(std::size_t states, std::size_t edges) {
  // Per edge: a list node and two stored edges in Graph (about 72 bytes), a pointer in
  // the adjacency. Per state: two edge vectors and a property in Graph, an adjacency
  // vector, a component, marks and a parent pointer for one search.
  return edges * 96 + states * 112;
}

std::optional<TerminationViolation> check_termination(std::size_t states,
                                                      std::span<const Edge> edges,
                                                      std::span<const StateId> ends) {
  // AG EF end: search backwards from a sink that every valid end points to.
  const std::size_t sink = states;
  Graph g(states + 1);
  for (const Edge& e : edges) boost::add_edge(e.from, e.to, g);
  for (const StateId end : ends) boost::add_edge(end, sink, g);
  std::vector<bool> reaches_end(states + 1, false);
  boost::breadth_first_search(boost::make_reverse_graph(g), sink,
                              boost::visitor(Marker(reaches_end)));

  // A strongly connected component of more than one state is a cycle of states that are
  // not valid ends (a valid end has no successors but itself).
  std::vector<int> component(states + 1);
  const int count = static_cast<int>(boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, g))));
  std::vector<std::size_t> size(static_cast<std::size_t>(count), 0);
  for (std::size_t v = 0; v < states; ++v) ++size[static_cast<std::size_t>(component[v])];
  auto on_cycle = [&](StateId v) { return size[static_cast<std::size_t>(component[v])] > 1; };

  std::vector<std::vector<const Edge*>> out(states);
  for (const Edge& e : edges) out[e.from].push_back(&e);
  for (std::size_t v = 0; v < states; ++v) {
    if (reaches_end[v]) continue;
    // Witness: onwards to a state without successors, else into a cycle (one must exist).
    TerminationViolation bad{.kind = TerminationViolation::Kind::NoWayToEnd,
                             .state = static_cast<StateId>(v)};
    if (auto stuck = path_to_first(bad.state, out, [&](StateId u) { return out[u].empty(); })) {
      bad.tail = std::move(stuck->first);
    } else if (auto loop = path_to_first(bad.state, out, on_cycle)) {
      bad.tail = std::move(loop->first);
      bad.cycle = cycle_through(loop->second, out);
    }
    return bad;
  }
  for (std::size_t v = 0; v < states; ++v)
    if (on_cycle(static_cast<StateId>(v)))
      return TerminationViolation{.kind = TerminationViolation::Kind::Livelock,
                                  .state = static_cast<StateId>(v),
                                  .cycle = cycle_through(static_cast<StateId>(v), out)};
  return std::nullopt;
}

}  // namespace sortcheck::checker
