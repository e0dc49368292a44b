#include "model/strategies/feasible_sequence.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace sortcheck::model {

namespace {

/// Throws std::invalid_argument unless `found` is a valid L for N agents (see the header).
void check_objects(std::span<const ConcurrentObject> found, int agents_total) {
  if (agents_total < 1) throw std::invalid_argument("feasible sequence: N must be at least 1");
  const auto n = static_cast<std::size_t>(agents_total);
  if (found.size() > n) throw std::invalid_argument("feasible sequence: more objects than agents");
  std::vector<bool> finder_seen(n, false);
  for (std::size_t i = 0; i < found.size(); ++i) {
    const ConcurrentObject& o = found[i];
    if (o.finder >= n) throw std::invalid_argument("feasible sequence: finder is not an agent");
    if (finder_seen[o.finder])
      throw std::invalid_argument("feasible sequence: an agent found two objects");
    finder_seen[o.finder] = true;
    if (o.agents < 1 || o.agents > agents_total)
      throw std::invalid_argument("feasible sequence: n_i must be between 1 and N");
    for (std::size_t j = 0; j < i; ++j)
      if (found[j].object == o.object)
        throw std::invalid_argument("feasible sequence: an object is listed twice");
  }
}

/// Throws std::invalid_argument unless `agent_rank` is empty or ranks all N agents with
/// distinct ranks for the finders.
void check_rank(std::span<const ConcurrentObject> found, int agents_total,
                std::span<const int> agent_rank) {
  if (agent_rank.empty()) return;
  if (agent_rank.size() != static_cast<std::size_t>(agents_total))
    throw std::invalid_argument("feasible sequence: agent_rank needs one rank per agent");
  for (std::size_t i = 0; i < found.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (agent_rank[found[i].finder] == agent_rank[found[j].finder])
        throw std::invalid_argument("feasible sequence: two finders share an agent priority");
}

/// Membership in F, indexed by agent id; throws std::invalid_argument on bad input.
std::vector<bool> free_mask(std::span<const ConcurrentObject> sequence, int agents_total,
                            std::span<const AgentId> free_agents) {
  check_objects(sequence, agents_total);
  std::vector<bool> in_f(static_cast<std::size_t>(agents_total), false);
  for (const AgentId a : free_agents) {
    if (a >= in_f.size()) throw std::invalid_argument("load balancing: helper is not an agent");
    in_f[a] = true;
  }
  for (const ConcurrentObject& o : sequence)
    if (in_f[o.finder]) throw std::invalid_argument("load balancing: a finder is listed in F");
  return in_f;
}

}  // namespace

FeasibleSequence find_feasible_sequence(std::span<const ConcurrentObject> found, int agents_total,
                                        std::span<const int> agent_rank) {
  check_objects(found, agents_total);
  check_rank(found, agents_total, agent_rank);
  const auto rank = [&](AgentId a) { return agent_rank.empty() ? int{a} : agent_rank[a]; };

  // Lin & Hsu §4.3, Find-feasible-sequence, Step 1: n_i non-decreasing, then agent priority.
  FeasibleSequence result{.sequence = {found.begin(), found.end()}};
  std::sort(result.sequence.begin(), result.sequence.end(),
            [&](const ConcurrentObject& a, const ConcurrentObject& b) {
              if (a.agents != b.agents) return a.agents < b.agents;
              return rank(a.finder) < rank(b.finder);
            });

  // Lin & Hsu §4.3, Find-feasible-sequence, Step 2.
  const std::size_t k = result.sequence.size();
  int c = agents_total - static_cast<int>(k);
  for (std::size_t i = 0; i < k; ++i) {
    if (c + 1 >= result.sequence[i].agents) {
      ++c;
      continue;
    }
    assert(i + 1 < k && "with n_i <= N the check cannot fail at s_k");
    result.feasible = false;
    result.first_unmovable = i;
    result.unsatisfied_begin = i + 1;  // The paper marks s_{i+1}..s_k, not s_i.
    return result;
  }
  // Lin & Hsu §4.3, Find-feasible-sequence, Step 3: s_1..s_k is a feasible sequence.
  result.first_unmovable = k;
  result.unsatisfied_begin = k;
  return result;
}

bool is_feasible(std::span<const ConcurrentObject> sequence, int agents_total) {
  check_objects(sequence, agents_total);
  // Lin & Hsu §4.3, Definition (feasible sequence): s_j is moved by F and r(s_1)..r(s_j).
  const int free_count = agents_total - static_cast<int>(sequence.size());
  for (std::size_t j = 1; j <= sequence.size(); ++j)
    if (free_count + static_cast<int>(j) < sequence[j - 1].agents) return false;
  return true;
}

std::vector<AgentId> non_finders(std::span<const ConcurrentObject> found, int agents_total) {
  check_objects(found, agents_total);
  std::vector<bool> in_g(static_cast<std::size_t>(agents_total), false);
  for (const ConcurrentObject& o : found) in_g[o.finder] = true;
  std::vector<AgentId> f;
  for (std::size_t a = 0; a < in_g.size(); ++a)
    if (!in_g[a]) f.push_back(static_cast<AgentId>(a));
  return f;
}

std::optional<AgentId> load_balancing(std::span<const ConcurrentObject> sequence, int agents_total,
                                      std::span<const AgentId> free_agents, AgentId self) {
  const std::vector<bool> in_f = free_mask(sequence, agents_total, free_agents);
  if (self >= in_f.size() || !in_f[self])
    throw std::invalid_argument("load balancing: the deciding agent is not in F");
  // Lin & Hsu §4.3, Load-balancing, Step 1: C_l = 1 for every object (its finder). C is
  // indexed by position in the sequence, which is I(s_j) up to renaming.
  std::vector<int> count(sequence.size(), 1);
  // Lin & Hsu §4.3, Load-balancing, Step 2.
  for (std::size_t i = 0; i < in_f.size(); ++i) {
    if (!in_f[i]) continue;
    for (std::size_t j = 0; j < sequence.size(); ++j) {
      if (count[j] >= sequence[j].agents) continue;
      if (i == self) return sequence[j].finder;  // r(s_j) is the selected agent, exit.
      ++count[j];
      break;  // Resolution: r_i counts for the first unfilled object only.
    }
    if (i == self) return std::nullopt;  // Every object already has n_l agents.
  }
  assert(false && "self is in F, so the loop reaches it");
  return std::nullopt;
}

std::vector<HelpAssignment> load_balancing_assignment(std::span<const ConcurrentObject> sequence,
                                                      int agents_total,
                                                      std::span<const AgentId> free_agents) {
  const std::vector<bool> in_f = free_mask(sequence, agents_total, free_agents);
  std::vector<int> count(sequence.size(), 1);  // Lin & Hsu §4.3, Load-balancing, Step 1.
  std::vector<HelpAssignment> out;
  for (std::size_t i = 0; i < in_f.size(); ++i) {  // Lin & Hsu §4.3, Load-balancing, Step 2.
    if (!in_f[i]) continue;
    HelpAssignment& e = out.emplace_back(HelpAssignment{.helper = static_cast<AgentId>(i)});
    for (std::size_t j = 0; j < sequence.size(); ++j) {
      if (count[j] >= sequence[j].agents) continue;
      e.helped = sequence[j].finder;
      e.object = sequence[j].object;
      ++count[j];
      break;
    }
  }
  return out;
}

}  // namespace sortcheck::model
