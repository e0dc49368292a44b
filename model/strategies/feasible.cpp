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

[[nodiscard]] ConcurrentObject element_of(const HelpRequest& r) {
  return {.object = r.object, .finder = r.requester, .agents = r.agents};
}

/// select-help on L = `found` (Lin & Hsu §4.3), answering one of `requests`, the helps the
/// agent holds that the reading keeps (each of them in `found`).
HelpChoice select_in(const LocalView& me, const std::vector<ConcurrentObject>& found,
                     std::span<const HelpRequest> requests,
                     std::span<const ObjectId> moved = {}) {
  if (requests.empty() && !(is_waiting(me.phase) && me.finder)) return {{}, "no request"};
  const bool in_g = is_waiting(me.phase) && me.finder;

  if (!in_g) {
    // Step 1: k = 1, the agent in G is the selected agent.
    if (found.size() == 1) return first_in_order(found, requests, me.self, "only requester");
    // Step 2: is there a feasible sequence in L?
    const FeasibleSequence fs = find_feasible_sequence(found, me.agents_total);
    if (!fs.feasible)  // Step 3, no: the order of the sorted sequence s_1..s_k.
      return first_in_order(fs.sequence, requests, me.self, "sorted sequence (infeasible)");
    // Step 3, yes: load-balancing selects the helped agent.
    // A finder of a kept L_t not waiting at its object has seen it moved (a finder away
    // from its object answers no help): that object needs nobody, and the finder is free.
    std::vector<ConcurrentObject> sequence = fs.sequence;
    std::erase_if(sequence, [&](const ConcurrentObject& c) { return c.finder == me.self; });
    const auto free = non_finders(sequence, me.agents_total);
    const auto helped = load_balancing(sequence, me.agents_total, free, me.self);
    if (!helped) return {{}, "load-balancing: no object needs it"};
    if (const int i = request_of(requests, *helped); i >= 0)
      return {{static_cast<std::uint16_t>(i)}, "load-balancing"};
    // A kept sequence's object already moved: "If rejected, try r(s_2)".
    return first_in_order(fs.sequence, requests, me.self, "load-balancing, next in sequence");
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
  if (me.readings.sorted_sequence == SortedSequence::Kept) {
    // A kept sequence is worked in its order ("If rejected, try r(s_2)"): past the objects
    // moved and those it holds no request of (it was rejected), its own object first means
    // it keeps waiting for it.
    for (const ConcurrentObject& c : fs.sequence) {
      if (std::find(moved.begin(), moved.end(), c.object) != moved.end()) continue;
      if (c.finder == me.self) return {{}, "kept sequence: own object is next, keeps waiting"};
      if (const int i = request_of(requests, c.finder); i >= 0)
        return {{static_cast<std::uint16_t>(i)}, "kept sequence (own unsatisfied)"};
    }
    return {{}, "kept sequence: no request to answer"};
  }
  return first_in_order(fs.sequence, requests, me.self, "sorted sequence (own unsatisfied)");
}

/// L as the agent knows it: the requests kept, and its own object if it waits as a finder.
[[nodiscard]] std::vector<ConcurrentObject> l_of(const LocalView& me,
                                                 std::span<const HelpRequest> requests) {
  std::vector<ConcurrentObject> l;
  for (const HelpRequest& r : requests) l.push_back(element_of(r));
  if (is_waiting(me.phase) && me.finder)
    l.push_back({.object = me.object, .finder = me.self, .agents = me.object_agents});
  return l;
}

}  // namespace

HelpChoice Feasible::select_help(const LocalView& me, std::span<const HelpRequest> requests) {
  if (me.readings.feasible_l == FeasibleL::Held) {
    if (requests.empty()) return {{}, "no request"};
    return select_in(me, l_of(me, requests), requests);
  }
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
  if (in_l.empty()) return {{}, "no request of L_t"};
  // `sorted-sequence=kept`: "kept by all agents till all objects in L are moved" (§4.3):
  // L is the whole L_t, moved objects included, while one of them still waits.
  std::vector<ConcurrentObject> l = l_of(me, in_l);
  std::vector<ObjectId> moved;
  if (me.readings.sorted_sequence == SortedSequence::Kept) {
    l.clear();
    for (const HelpRequest& r : me.found_large) {
      if (r.batch != t) continue;
      l.push_back(element_of(r));
      if (!r.object_waiting) moved.push_back(r.object);
    }
  }
  HelpChoice choice = select_in(me, l, in_l, moved);
  for (std::uint16_t& k : choice.allowed) k = index[k];
  return choice;
}

}  // namespace sortcheck::model
