#pragma once
/// The modules of the one-thread search (checker/explorer.hpp), outside its loop: the
/// checkpoints (checker/checkpoint.hpp's file format) that `--checkpoint` writes between
/// two expansions and `--resume` reads back, checked part by part against the model; and
/// the drawn graph (`--graph`). The search hands over references to what it keeps
/// (`SequentialSearch`).

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "checker/checkpoint.hpp"
#include "checker/frontier.hpp"
#include "checker/options.hpp"
#include "checker/search_core.hpp"
#include "checker/search_store.hpp"
#include "checker/termination.hpp"
#include "checker/transition_system.hpp"

namespace sortcheck::checker::detail {

/// What the one-thread search keeps, by reference: all a checkpoint holds.
template <StorableSystem M>
struct SequentialSearch {
  SearchStore<M>& store;
  Frontier& frontier;
  StateId& first_end;  ///< The first valid end found, or no_state.
  std::vector<StateId>& ends;
  std::vector<Edge>& edges;
  Stats& stats;
  std::uint32_t& expanding_depth;
  StateId& next_level_first;
};

/// The drawing (CheckOptions::graph), once the search is over: every state and edge, unless
/// there are more states than `graph.max_states`.
template <StorableSystem M>
void draw_graph(Graph& graph, const SequentialSearch<M>& search) {
  graph.total_states = search.store.size();
  if (graph.max_states != 0 && search.store.size() > graph.max_states) return;
  for (StateId v = 0; v < search.store.size(); ++v)
    search.store.read(v, graph.states.emplace_back());
  for (const Edge& e : search.edges) graph.arcs.push_back({e.from, e.to});
}

/// Writes `search` to `options.checkpoint`: the store in id order with parents, the
/// frontier, the ends and edges so far, the counters. One that cannot be written is a
/// warning on stderr: the search goes on without it.
template <StorableSystem M>
void save_checkpoint(const CheckOptions& options, const SequentialSearch<M>& search) {
  try {
    CheckpointWriter w(options.checkpoint, options.fingerprint);
    std::vector<std::uint8_t> held;
    w.number(search.store.size());
    for (StateId v = 0; v < search.store.size(); ++v) {
      const Parent p = search.store.parent(v);
      w.number(p.parent == no_state ? 0 : std::uint64_t{p.parent} + 1);
      w.number(p.action);
      search.store.read(v, held);
      w.bytes(held);
    }
    search.frontier.save(w);
    w.number(search.first_end == no_state ? 0 : std::uint64_t{search.first_end} + 1);
    w.number(search.ends.size());
    for (const StateId e : search.ends) w.number(e);
    w.number(search.edges.size());
    for (const Edge& e : search.edges) {
      w.number(e.from);
      w.number(e.to);
      w.number(e.action);
    }
    for (const std::uint64_t v :
         {std::uint64_t{search.stats.transitions}, std::uint64_t{search.stats.depth},
          search.stats.expanded, search.stats.reduced_expanded,
          std::uint64_t{search.expanding_depth}, std::uint64_t{search.next_level_first}})
      w.number(v);
    w.commit();
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "warning: %s\n", e.what());
    std::fflush(stderr);
  }
}

/// Fills an empty `search` from `options.resume`. Checked whole (its checksum) on open,
/// then each part against the others and the model before any state is expanded: a file
/// that passes is one this search could have written. Throws CheckpointError.
template <StorableSystem M>
void restore_checkpoint(const M& model, const Judge<M>& judge, const CheckOptions& options,
                        bool keep_edges, bool reduce, SequentialSearch<M>& search) {
  using State = typename M::State;
  const Property<M>* const terminates = judge.terminates();
  State s;
  std::vector<std::uint8_t> bytes;
  // Checked whole (its checksum) on open, then each part against the others and the model
  // before any state is expanded: a file that passes is one this search could have written.
  CheckpointReader r(options.resume, options.fingerprint);
  std::vector<State> initial;
  model.init_states(initial);
  const std::uint64_t n = r.count_below(no_state, 3, "the number of states");
  std::vector<std::uint32_t> depths(n);  // Actions from an initial state, by id.
  std::vector<std::uint8_t> held, root;
  std::vector<StateId> valid_ends;  // Every valid end, in id order.
  StateId roots = 0, last_parent = 0;
  for (StateId v = 0; v < n; ++v) {
    const std::uint64_t parent = r.number_below(v + 1, "a parent");  // Parents come first.
    const auto action =
        static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32, "an action"));
    r.bytes(held);
    if constexpr (!HasCodec<M>)
      if (held.size() != sizeof(State)) r.fail("a state of the wrong size");
    try {
      decode_state(model, held, s);
    } catch (const std::exception& e) {
      r.fail("state " + std::to_string(v) + ": " + e.what());
    }
    // The store splits a state as `encode` leaves it: decoded and encoded again.
    search.store.encode(s, bytes);
    if (bytes != held) r.fail("a state not encoded as this search encodes it");
    if (parent == 0) {  // The initial states come first, in order, each as the model has it.
      if (v != roots || action >= initial.size() || (v > 0 && action <= last_parent))
        r.fail("an initial state out of place");
      search.store.encode(initial[action], root);
      if (root != held) r.fail("an initial state that is not one");
      roots = v + 1;
      last_parent = action;
    } else {
      // BFS expands in id order: the parents of later states come later.
      if (options.order == SearchOrder::Bfs && v > roots && parent - 1 < last_parent)
        r.fail("parents out of breadth-first order");
      last_parent = static_cast<StateId>(parent - 1);
      depths[v] = depths[last_parent] + 1;
    }
    // The search stops at a violation, before any checkpoint.
    if (const auto* p = judge.first_failing(s, Expectation::Always))
      r.fail("a state that violates " + std::string(p->name));
    if (model.is_valid_end(s)) valid_ends.push_back(v);
    const auto [id, fresh] = search.store.insert(
        bytes, Parent{parent == 0 ? no_state : static_cast<StateId>(parent - 1), action});
    if (!fresh || id != v) r.fail("a state stored twice");
  }
  const auto restored = search.frontier.restore(r, depths);
  for (StateId v = roots; v < n; ++v)
    if (!restored.expanded[search.store.parent(v).parent]) r.fail("a parent never expanded");
  const std::uint64_t end = r.number_below(n + 1, "the first valid end");
  search.first_end = end == 0 ? no_state : static_cast<StateId>(end - 1);
  if (search.first_end != (valid_ends.empty() ? no_state : valid_ends.front()))
    r.fail("the first valid end is not the first state that is one");
  if (terminates == nullptr) valid_ends.clear();  // Kept for termination alone.
  search.ends.resize(r.count_below(n + 1, 1, "the number of valid ends"));
  for (StateId& e : search.ends) e = static_cast<StateId>(r.number_below(n, "a valid end"));
  if (search.ends != valid_ends) r.fail("the valid ends are not the states that are ones");
  // Edges from expanded states, none to themselves; none kept unless asked for.
  search.edges.resize(
      r.count_below(keep_edges ? std::uint64_t{1} << 40 : 1, 3, "the number of edges"));
  for (Edge& e : search.edges) {
    e = {static_cast<StateId>(r.number_below(n, "an edge")),
         static_cast<StateId>(r.number_below(n, "an edge")),
         static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32, "an action"))};
    if (e.from == e.to || !restored.expanded[e.from]) r.fail("an edge the search never drew");
  }
  // The counters: every state but the initial ones found by a transition, every expanded
  // state popped once, BFS's level bookkeeping as the frontier has it.
  search.stats.transitions = r.number();
  search.stats.depth = static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32));
  search.stats.expanded = r.number();
  search.stats.reduced_expanded = r.number();
  search.expanding_depth = static_cast<std::uint32_t>(r.number_below(std::uint64_t{1} << 32));
  search.next_level_first = static_cast<StateId>(r.number_below(n + 1, "the next level's start"));
  if (search.stats.transitions < std::max<std::uint64_t>(n - roots, search.edges.size()))
    r.fail("fewer transitions than states or edges found");
  if (search.stats.depth != restored.max_depth)
    r.fail("the depth is not the deepest expanded state's");
  if (search.stats.expanded != static_cast<std::uint64_t>(std::count(
                                   restored.expanded.begin(), restored.expanded.end(), true)))
    r.fail("the states expanded are not those off the frontier");
  if (search.stats.reduced_expanded > (reduce ? search.stats.expanded : 0))
    r.fail("more states expanded by stubborn sets than expanded");
  if (restored.level ? *restored.level != std::pair{search.expanding_depth, search.next_level_first}
                     : search.expanding_depth > restored.max_depth || search.next_level_first > n)
    r.fail("the level being expanded is not the frontier's");
  r.end();
}

}  // namespace sortcheck::checker::detail
