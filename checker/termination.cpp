#include "checker/termination.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <boost/iterator/transform_iterator.hpp>
#include <cassert>
#include <deque>

namespace sortcheck::checker {

namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS>;

/// Thrown out of a Boost.Graph search when `stop` says so.
struct Stopped {};

/// Records every vertex the search discovers; asks `stop` every 64 Ki vertices.
class Marker : public boost::default_bfs_visitor {
 public:
  Marker(std::vector<bool>& seen, FunctionRef<bool()> stop) : seen_(&seen), stop_(stop) {}
  template <class Vertex, class G>
  void discover_vertex(Vertex v, const G&) {
    (*seen_)[v] = true;
    if ((++count_ & 0xFFFF) == 0 && stop_()) throw Stopped{};
  }

 private:
  std::vector<bool>* seen_;
  FunctionRef<bool()> stop_;
  std::size_t count_ = 0;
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

std::size_t acyclic_check_memory_bytes(std::size_t states, std::size_t edges) {
  // Per edge: its target in the row copy. Per state: a row offset, a colour, two marks,
  // and a depth-first stack entry at worst.
  return edges * sizeof(StateId) + states * 72;
}

namespace {

/// Whether the graph has no cycle and every state without successors is a valid end: then
/// every run ends in a valid end (AG EF end, and no livelock).
bool acyclic_with_valid_sinks(std::size_t states, std::span<const Edge> edges,
                              std::span<const StateId> ends) {
  std::vector<bool> has_successor(states, false), is_end(states, false);
  for (const Edge& e : edges) has_successor[e.from] = true;
  for (const StateId end : ends) is_end[end] = true;
  for (std::size_t v = 0; v < states; ++v)
    if (!has_successor[v] && !is_end[v]) return false;
  using Rows =
      boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
                                         boost::no_property, StateId, std::size_t>;
  const auto as_pair = [](const Edge& e) { return std::pair<StateId, StateId>(e.from, e.to); };
  const Rows g(boost::edges_are_unsorted_multi_pass,
               boost::make_transform_iterator(edges.begin(), as_pair),
               boost::make_transform_iterator(edges.end(), as_pair), static_cast<StateId>(states));
  try {
    boost::topological_sort(g, boost::make_function_output_iterator([](StateId) {}));
  } catch (const boost::not_a_dag&) {
    return false;
  }
  return true;
}

/// The full analysis: the first state that cannot finish, or the first cycle.
std::optional<TerminationViolation> find_violation(std::size_t states, std::span<const Edge> edges,
                                                   std::span<const StateId> ends,
                                                   FunctionRef<bool()> stop) {
  // AG EF end: search backwards from a sink that every valid end points to.
  const std::size_t sink = states;
  Graph g(states + 1);
  for (const Edge& e : edges) boost::add_edge(e.from, e.to, g);
  for (const StateId end : ends) boost::add_edge(end, sink, g);
  std::vector<bool> reaches_end(states + 1, false);
  boost::breadth_first_search(boost::make_reverse_graph(g), sink,
                              boost::visitor(Marker(reaches_end, stop)));
  if (stop()) throw Stopped{};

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

}  // namespace

TerminationOutcome check_termination(std::size_t states, std::span<const Edge> edges,
                                     std::span<const StateId> ends, std::size_t budget_bytes,
                                     FunctionRef<bool()> stop) {
  if (acyclic_check_memory_bytes(states, edges.size()) > budget_bytes)
    return {.out_of_memory = true};
  if (stop()) return {.stopped = true};
  if (acyclic_with_valid_sinks(states, edges, ends)) return {};
  if (termination_memory_bytes(states, edges.size()) > budget_bytes) return {.out_of_memory = true};
  if (stop()) return {.stopped = true};
  std::optional<TerminationViolation> violation;
  try {
    violation = find_violation(states, edges, ends, stop);
  } catch (const Stopped&) {
    return {.stopped = true};
  }
  // The light pass found a cycle or a bad end, so the full analysis finds it too.
  assert(violation.has_value());
  return {.violation = std::move(violation)};
}

}  // namespace sortcheck::checker
