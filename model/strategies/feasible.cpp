#include "model/strategies/feasible.hpp"

#include <algorithm>

#include "model/strategies/feasible_sequence.hpp"

namespace sortcheck::model {

namespace {

/// The request of `finder`'s object, as an index into `requests`, or -1.
int request_of(std::span<const HelpRequest> requests, AgentId finder) {
  for (std::size_t i = 0; i < requests.size(); ++i)
    if (requests[i].requester == finder) return static_cast<int>(i);
  return -1;
}

/// The first request in the order of `sequence`, skipping `self`'s own object.
HelpChoice first_in_order(std::span<const ConcurrentObject> sequence,
                          std::span<const HelpRequest> requests, AgentId self,
                          std::string_view rule) {
  for (const ConcurrentObject& c : sequence) {
    if (c.finder == self) continue;
    if (const int i = request_of(requests, c.finder); i >= 0)
      return {{static_cast<std::uint16_t>(i)}, rule};
  }
  return {{}, rule};
}

/// select-help over L as given: the requests the reading keeps.
HelpChoice select_in(const LocalView& me, std::span<const HelpRequest> requests) {
  if (requests.empty()) return {{}, "no request"};
  std::vector<ConcurrentObject> found;
  for (const HelpRequest& r : requests)
    found.push_back({.object = r.object, .finder = r.requester, .agents = r.agents});
  const bool in_g = is_waiting(me.phase) && me.finder;
  if (in_g) found.push_back({.object = me.object, .finder = me.self, .agents = me.object_agents});

  if (!in_g) {
    // Step 1: k = 1, the agent in G is the selected agent.
    if (found.size() == 1) return {{0}, "only requester"};
    // Step 2: is there a feasible sequence in L?
    const FeasibleSequence fs = find_feasible_sequence(found, me.agents_total);
    if (!fs.feasible)  // Step 3, no: the order of the sorted sequence s_1..s_k.
      return first_in_order(fs.sequence, requests, me.self, "sorted sequence (infeasible)");
    // Step 3, yes: load-balancing selects the helped agent.
    const auto free = non_finders(found, me.agents_total);
    const auto helped = load_balancing(fs.sequence, me.agents_total, free, me.self);
    if (!helped) return {{}, "load-balancing: no object needs it"};
    return {{static_cast<std::uint16_t>(request_of(requests, *helped))}, "load-balancing"};
  }

  // A waiting agent of G (Lin & Hsu §4.3, steps 1-2 for agents in (I-)WAITING): it stays
  // while L has a feasible sequence; otherwise, if its object is unsatisfied, it helps in
  // the sorted order. The text says "according to the order of s_{i+1}..s_k", but its own
  // example has r2 (o2 unsatisfied) help r1 (o1 = s_1): we follow the example and take the
  // whole sorted sequence (docs/model.md "Feasible").
  const FeasibleSequence fs = find_feasible_sequence(found, me.agents_total);
  if (fs.feasible) return {{}, "feasible sequence: keeps waiting"};
  const auto unsatisfied = fs.unsatisfied();
  const bool mine_unsatisfied =
      std::any_of(unsatisfied.begin(), unsatisfied.end(),
                  [&](const ConcurrentObject& c) { return c.finder == me.self; });
  if (!mine_unsatisfied) return {{}, "own object satisfiable: keeps waiting"};
  return first_in_order(fs.sequence, requests, me.self, "sorted sequence (own unsatisfied)");
}

}  // namespace

HelpChoice Feasible::select_help(const LocalView& me, std::span<const HelpRequest> requests) {
  if (me.readings.feasible_l == FeasibleL::Held) return select_in(me, requests);
  // `feasible-l=found-together`: the paper's L_t, the objects found in one time unit t
  // (Lin & Hsu §4.3), still waiting. A waiting finder's t is its own object's unit; another
  // agent's, the earliest unit among the waiting objects it holds helps for.
  const bool in_g = me.phase == Phase::Waiting && me.finder;
  int t = in_g ? me.object_batch : 0;
  if (!in_g)
    for (const HelpRequest& r : requests)
      if (r.object_waiting && r.batch > 0 && (t == 0 || r.batch < t)) t = r.batch;
  std::vector<HelpRequest> in_l;
  std::vector<std::uint16_t> index;
  for (std::size_t i = 0; i < requests.size(); ++i)
    if (requests[i].object_waiting && requests[i].batch == t) {
      in_l.push_back(requests[i]);
      index.push_back(static_cast<std::uint16_t>(i));
    }
  HelpChoice choice = select_in(me, in_l);
  for (std::uint16_t& k : choice.allowed) k = index[k];
  return choice;
}

}  // namespace sortcheck::model
