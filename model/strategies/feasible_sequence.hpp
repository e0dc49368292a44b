#pragma once
/// The feasible-sequence scheme of Lin & Hsu §4.3: Algorithm Find-feasible-sequence and
/// Algorithm Load-balancing, as pure functions of the set L of large objects found at the
/// same time.
///
/// Notation (Lin & Hsu §4): R is the N agents r_1..r_N (here ids 0..N-1, printed r1..rN);
/// L = {o_i} the k large objects found at the same time t; r(o_i) the agent that found o_i;
/// G = {r(o_i)} the finders; F = R \ G, so |F| = N - k; n_i the number of agents needed to
/// move o_i, the finder included. The paper assumes N >= n_max, and every function here
/// requires 1 <= n_i <= N.
///
/// Small objects (n_i = 1) are never in the paper's L (Fact 1), but both algorithms are
/// well defined for them: such an object is movable by its finder alone and never takes a
/// helper. The functions accept n_i = 1 so that callers need not filter.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "model/message.hpp"

namespace sortcheck::model {

/// An element of L: a large object found at the same time as the others, with its finder.
struct ConcurrentObject {
  ObjectId object = 0;
  AgentId finder = 0;  ///< r(o_i), an agent of G.
  int agents = 0;      ///< n_i, the finder included.
  friend constexpr bool operator==(const ConcurrentObject&, const ConcurrentObject&) = default;
};

/// The outcome of Find-feasible-sequence (Lin & Hsu §4.3).
///
/// If `feasible`, `sequence` is a feasible sequence and both indices equal k. Otherwise the
/// check of Step 2 failed at s_i = `sequence[first_unmovable]` (0-based), and the paper's
/// marked "unsatisfied sequence" s_{i+1}..s_k is `sequence[unsatisfied_begin..k)`, with
/// `unsatisfied_begin == first_unmovable + 1`. Under the paper's N >= n_max the check never
/// fails at s_k, so an infeasible result always has a non-empty unsatisfied suffix.
struct FeasibleSequence {
  std::vector<ConcurrentObject> sequence;  ///< s_1..s_k, sorted as in Step 1.
  bool feasible = true;
  std::size_t first_unmovable = 0;    ///< Index of the s_i the check failed at; k if feasible.
  std::size_t unsatisfied_begin = 0;  ///< Index of s_{i+1}; k if feasible.

  /// The marked unsatisfied objects s_{i+1}..s_k (empty if feasible).
  [[nodiscard]] std::span<const ConcurrentObject> unsatisfied() const {
    return std::span(sequence).subspan(unsatisfied_begin);
  }
};

/// Runs Algorithm Find-feasible-sequence (Lin & Hsu §4.3) on L = `found` with N =
/// `agents_total` agents.
///
/// Step 1 sorts L by n_i non-decreasing, ties by the agent priority of the finders. The
/// paper does not define agent priority; `agent_rank[a]` is the rank of agent a (lower =
/// higher priority). Modelling choice: an empty `agent_rank` means lower agent id = higher
/// priority, which reproduces the paper's "the sorted sequence of L is o_1, o_2" for
/// n_1 = n_2 = 4. A non-empty `agent_rank` has N entries, distinct among the finders, so
/// every agent computes the same sequence. The order of `found` does not matter.
///
/// Step 2 checks C + 1 >= n_{s_i} for C = N - k + (i - 1), i = 1..k: s_i is then movable
/// by F and r(s_1)..r(s_i), as the definition of feasible sequence requires.
///
/// Throws std::invalid_argument unless N >= 1, k <= N, objects and finders are distinct,
/// every finder is below N, every 1 <= n_i <= N, and `agent_rank` is as above.
[[nodiscard]] FeasibleSequence find_feasible_sequence(std::span<const ConcurrentObject> found,
                                                      int agents_total,
                                                      std::span<const int> agent_rank = {});

/// Whether `sequence` (a permutation of L, so k = its size) is a feasible sequence, checked
/// from the definition (Lin & Hsu §4.3): for j = 1..k, s_j is moved by the N - k agents of F
/// and r(s_1)..r(s_j), i.e. (N - k) + j >= n_{s_j}.
///
/// Independent of Find-feasible-sequence, so tests use it as the oracle. Throws
/// std::invalid_argument on the same bad input as find_feasible_sequence.
[[nodiscard]] bool is_feasible(std::span<const ConcurrentObject> sequence, int agents_total);

/// F = R \ G (Lin & Hsu §4): the agents, in id order, that found none of `found`.
[[nodiscard]] std::vector<AgentId> non_finders(std::span<const ConcurrentObject> found,
                                               int agents_total);

/// Runs Algorithm Load-balancing (Lin & Hsu §4.3) for the agent `self` of F: returns the
/// selected (helped) agent r(s_j), or nothing if every object of `sequence` already has
/// its n_l agents counting the helpers before `self`.
///
/// C_l starts at 1 (the finder) for every object; the agents of `free_agents` are taken in
/// id order (the paper's "for 1 <= i <= N if r_i in F"), and each is given to the first
/// s_j of `sequence` with C_l < n_l, which then counts it (C_l = C_l + 1). Resolution: the
/// paper's inner loop has no "break" after C_l = C_l + 1; read literally, one agent would
/// count towards every unfilled object, so each agent is counted once, for the first.
///
/// `sequence` is normally FeasibleSequence::sequence and `free_agents` non_finders() (the
/// paper's F); any subset of R \ G in any order is accepted. Throws std::invalid_argument
/// on bad `sequence` (as find_feasible_sequence), if an agent of `free_agents` is a finder
/// or not below N, or if `self` is not in `free_agents`.
[[nodiscard]] std::optional<AgentId> load_balancing(std::span<const ConcurrentObject> sequence,
                                                    int agents_total,
                                                    std::span<const AgentId> free_agents,
                                                    AgentId self);

/// One agent of F and what Load-balancing selects for it.
struct HelpAssignment {
  AgentId helper = 0;             ///< r_i in F.
  std::optional<AgentId> helped;  ///< r(s_j), the selected agent; empty if none needs help.
  ObjectId object = no_object;    ///< s_j; no_object if `helped` is empty.
  friend constexpr bool operator==(const HelpAssignment&, const HelpAssignment&) = default;
};

/// Load-balancing (Lin & Hsu §4.3) run to the end instead of exiting at `self`: what every
/// agent of F computes identically, one entry per agent of `free_agents`, in id order.
/// For each entry e, load_balancing(sequence, N, free_agents, e.helper) == e.helped.
/// Throws like load_balancing (without the `self` check).
[[nodiscard]] std::vector<HelpAssignment> load_balancing_assignment(
    std::span<const ConcurrentObject> sequence, int agents_total,
    std::span<const AgentId> free_agents);

}  // namespace sortcheck::model
