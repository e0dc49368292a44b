/// Lin & Hsu §4.3: Find-feasible-sequence and Load-balancing, against the paper's three
/// examples, against brute force over every permutation, and for the load-balancing
/// invariants every agent of F relies on.

#include "model/strategies/feasible_sequence.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace sortcheck::testing {
namespace {

using model::AgentId;
using model::ConcurrentObject;
using model::find_feasible_sequence;
using model::is_feasible;
using model::load_balancing;
using model::load_balancing_assignment;
using model::non_finders;
using model::ObjectId;

// The paper's ids are 1-based (r1, o1); ours are 0-based.
constexpr AgentId r1 = 0, r2 = 1;
constexpr ObjectId o1 = 0, o2 = 1;
constexpr int paper_n = 4;  // R = {r1, r2, r3, r4}.

/// L = {o1, o2}, G = {r1, r2}, r(o1) = r1, r(o2) = r2 (Lin & Hsu §4.3 examples).
std::vector<ConcurrentObject> paper_l(int n1, int n2) {
  return {{.object = o1, .finder = r1, .agents = n1}, {.object = o2, .finder = r2, .agents = n2}};
}

std::vector<ObjectId> objects_of(const std::vector<ConcurrentObject>& seq) {
  std::vector<ObjectId> ids;
  for (const auto& o : seq) ids.push_back(o.object);
  return ids;
}

TEST(FeasibleSequence, PaperExampleN3N2BothOrdersFeasible) {
  const auto l = paper_l(3, 2);
  EXPECT_TRUE(is_feasible(std::vector{l[0], l[1]}, paper_n));  // o1, o2
  EXPECT_TRUE(is_feasible(std::vector{l[1], l[0]}, paper_n));  // o2, o1
  const auto r = find_feasible_sequence(l, paper_n);
  EXPECT_TRUE(r.feasible);
  EXPECT_TRUE(is_feasible(r.sequence, paper_n));
  EXPECT_EQ(objects_of(r.sequence), (std::vector{o2, o1}));  // n non-decreasing.
  EXPECT_TRUE(r.unsatisfied().empty());
}

TEST(FeasibleSequence, PaperExampleN3N4OnlyO1O2Feasible) {
  const auto l = paper_l(3, 4);
  EXPECT_TRUE(is_feasible(std::vector{l[0], l[1]}, paper_n));
  EXPECT_FALSE(is_feasible(std::vector{l[1], l[0]}, paper_n));
  const auto r = find_feasible_sequence(l, paper_n);
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(objects_of(r.sequence), (std::vector{o1, o2}));
}

TEST(FeasibleSequence, PaperExampleN4N4NoFeasibleSequence) {
  const auto l = paper_l(4, 4);
  EXPECT_FALSE(is_feasible(std::vector{l[0], l[1]}, paper_n));
  EXPECT_FALSE(is_feasible(std::vector{l[1], l[0]}, paper_n));
  const auto r = find_feasible_sequence(l, paper_n);
  EXPECT_FALSE(r.feasible);
  // "the sorted sequence of L is o1, o2": the tie broken by r1 before r2.
  EXPECT_EQ(objects_of(r.sequence), (std::vector{o1, o2}));
  // The check fails at s_1 = o1 (C + 1 = 3 < 4); the marked suffix s_2..s_k is {o2}, whose
  // finder r2 "must exit WAITING state and go to help r1".
  EXPECT_EQ(r.first_unmovable, 0u);
  EXPECT_EQ(r.unsatisfied_begin, 1u);
  ASSERT_EQ(r.unsatisfied().size(), 1u);
  EXPECT_EQ(r.unsatisfied()[0].object, o2);
  EXPECT_EQ(r.unsatisfied()[0].finder, r2);
}

TEST(FeasibleSequence, TiesFollowTheGivenAgentPriority) {
  const auto l = paper_l(4, 4);
  const std::vector<int> r2_first{1, 0, 2, 3};
  EXPECT_EQ(objects_of(find_feasible_sequence(l, paper_n, r2_first).sequence),
            (std::vector{o2, o1}));
  const std::vector reversed{l[1], l[0]};  // Input order does not matter.
  EXPECT_EQ(objects_of(find_feasible_sequence(reversed, paper_n).sequence), (std::vector{o1, o2}));
}

TEST(FeasibleSequence, EmptyListIsFeasible) {
  const auto r = find_feasible_sequence({}, 3);
  EXPECT_TRUE(r.feasible);
  EXPECT_TRUE(r.sequence.empty());
  EXPECT_TRUE(is_feasible({}, 3));
}

TEST(FeasibleSequence, RejectsBadInput) {
  using L = std::vector<ConcurrentObject>;
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 2}}, 0), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 1}, {1, 1, 1}}, 1), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 2}, {1, 0, 2}}, 4), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 2}, {0, 1, 2}}, 4), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 4, 2}}, 4), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 5}}, 4), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 0}}, 4), std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 2}}, 4, std::vector{0, 1}),
               std::invalid_argument);
  EXPECT_THROW((void)find_feasible_sequence(L{{0, 0, 2}, {1, 1, 2}}, 4, std::vector{0, 0, 1, 2}),
               std::invalid_argument);
  EXPECT_THROW((void)is_feasible(L{{0, 0, 5}}, 4), std::invalid_argument);
}

/// Calls `visit(N, L)` for every N <= 8 and every multiset {n_i} of k <= min(6, N) values
/// in 1..N, each object given a distinct finder drawn from a fixed shuffle of R (so G and F
/// interleave) and listed in reverse sorted order (so the input is not pre-sorted).
void for_each_instance(
    const std::function<void(int, const std::vector<ConcurrentObject>&)>& visit) {
  std::mt19937 rng(20240611);
  for (int n = 1; n <= 8; ++n) {
    for (int k = 0; k <= std::min(6, n); ++k) {
      std::vector<AgentId> agents(static_cast<std::size_t>(n));
      std::iota(agents.begin(), agents.end(), AgentId{0});
      std::vector<int> need(static_cast<std::size_t>(k), 1);  // Non-decreasing n_i.
      while (true) {
        std::shuffle(agents.begin(), agents.end(), rng);
        std::vector<ConcurrentObject> l;
        for (std::size_t i = need.size(); i-- > 0;)
          l.push_back({.object = static_cast<ObjectId>(i), .finder = agents[i], .agents = need[i]});
        visit(n, l);
        // Next non-decreasing vector in 1..n.
        std::size_t pos = need.size();
        while (pos > 0 && need[pos - 1] == n) --pos;
        if (pos == 0) break;
        const int v = need[pos - 1] + 1;
        std::fill(need.begin() + static_cast<std::ptrdiff_t>(pos - 1), need.end(), v);
      }
    }
  }
}

/// Some permutation of `l` is a feasible sequence (brute force via is_feasible).
bool some_permutation_feasible(std::vector<ConcurrentObject> l, int n) {
  const auto by_object = [](const ConcurrentObject& a, const ConcurrentObject& b) {
    return a.object < b.object;
  };
  std::sort(l.begin(), l.end(), by_object);
  do {
    if (is_feasible(l, n)) return true;
  } while (std::next_permutation(l.begin(), l.end(), by_object));
  return false;
}

TEST(FeasibleSequence, AgreesWithBruteForceOverAllPermutations) {
  int instances = 0, feasible = 0;
  for_each_instance([&](int n, const std::vector<ConcurrentObject>& l) {
    ++instances;
    const auto r = find_feasible_sequence(l, n);
    const bool exists = some_permutation_feasible(l, n);
    ASSERT_EQ(r.feasible, exists) << "N=" << n << " k=" << l.size();
    feasible += exists ? 1 : 0;
    // The result is a permutation of L, sorted by n_i then finder id (Step 1).
    ASSERT_TRUE(std::is_permutation(r.sequence.begin(), r.sequence.end(), l.begin(), l.end()));
    ASSERT_TRUE(std::is_sorted(r.sequence.begin(), r.sequence.end(), [](auto& a, auto& b) {
      return a.agents != b.agents ? a.agents < b.agents : a.finder < b.finder;
    }));
    if (r.feasible) {
      ASSERT_TRUE(is_feasible(r.sequence, n));
      ASSERT_EQ(r.unsatisfied_begin, l.size());
      return;
    }
    // Infeasible: s_1..s_{i-1} movable in turn, s_i not, and the marked suffix non-empty.
    const int free_count = n - static_cast<int>(l.size());
    const std::size_t i = r.first_unmovable;
    ASSERT_LT(i + 1, l.size());
    ASSERT_EQ(r.unsatisfied_begin, i + 1);
    for (std::size_t j = 0; j < i; ++j)
      ASSERT_GE(free_count + static_cast<int>(j) + 1, r.sequence[j].agents);
    ASSERT_LT(free_count + static_cast<int>(i) + 1, r.sequence[i].agents);
  });
  EXPECT_GT(feasible, 0);
  EXPECT_LT(feasible, instances);
}

TEST(LoadBalancing, PaperExampleN3N2SpreadsF) {
  const auto r = find_feasible_sequence(paper_l(3, 2), paper_n);  // o2, o1
  const auto f = non_finders(r.sequence, paper_n);
  ASSERT_EQ(f, (std::vector<AgentId>{2, 3}));  // r3, r4
  // r3 fills o2 (n = 2); r4 goes on to o1 (n = 3), which still needs one more after that.
  EXPECT_EQ(load_balancing(r.sequence, paper_n, f, 2), std::optional<AgentId>{r2});
  EXPECT_EQ(load_balancing(r.sequence, paper_n, f, 3), std::optional<AgentId>{r1});
  const std::vector<model::HelpAssignment> expected{{.helper = 2, .helped = r2, .object = o2},
                                                    {.helper = 3, .helped = r1, .object = o1}};
  EXPECT_EQ(load_balancing_assignment(r.sequence, paper_n, f), expected);
}

TEST(LoadBalancing, SurplusAgentsSelectNobody) {
  const std::vector<ConcurrentObject> l{{.object = 0, .finder = 0, .agents = 2}};
  const auto f = non_finders(l, 4);
  EXPECT_EQ(load_balancing(l, 4, f, 1), std::optional<AgentId>{0});
  EXPECT_EQ(load_balancing(l, 4, f, 2), std::nullopt);
  EXPECT_EQ(load_balancing(l, 4, f, 3), std::nullopt);
}

TEST(LoadBalancing, RejectsBadInput) {
  const auto l = paper_l(3, 2);
  const std::vector<AgentId> f{2, 3};
  EXPECT_THROW((void)load_balancing(l, paper_n, f, r1), std::invalid_argument);  // r1 is in G.
  EXPECT_THROW((void)load_balancing(l, paper_n, std::vector<AgentId>{1, 2}, 2),
               std::invalid_argument);  // F and G overlap.
  EXPECT_THROW((void)load_balancing_assignment(l, paper_n, std::vector<AgentId>{4}),
               std::invalid_argument);  // r5 does not exist.
}

/// The invariants of Load-balancing on one sequence and F = R \ G.
void check_load_balancing(const std::vector<ConcurrentObject>& seq, int n) {
  const auto f = non_finders(seq, n);
  const auto assignment = load_balancing_assignment(seq, n, f);
  ASSERT_EQ(assignment.size(), f.size());
  std::vector<int> helpers(seq.size(), 0);
  std::size_t last_position = 0;
  bool someone_idle = false;
  for (std::size_t a = 0; a < assignment.size(); ++a) {
    const auto& e = assignment[a];
    ASSERT_EQ(e.helper, f[a]);
    // Every agent of F computes the same assignment on its own.
    ASSERT_EQ(load_balancing(seq, n, f, e.helper), e.helped);
    if (!e.helped) {
      ASSERT_EQ(e.object, model::no_object);
      someone_idle = true;
      continue;
    }
    ASSERT_FALSE(someone_idle) << "an agent helps after an earlier one found nobody";
    const auto it = std::find_if(seq.begin(), seq.end(),
                                 [&](const ConcurrentObject& o) { return o.object == e.object; });
    ASSERT_NE(it, seq.end());
    ASSERT_EQ(it->finder, *e.helped);
    const auto position = static_cast<std::size_t>(it - seq.begin());
    ASSERT_GE(position, last_position) << "F fills the sequence in order";
    last_position = position;
    ++helpers[position];
  }
  for (std::size_t j = 0; j < seq.size(); ++j) {
    ASSERT_LE(helpers[j], seq[j].agents - 1) << "no object takes more than n_l - 1 helpers";
    // An agent of F is left without an object only if every object has C_l = n_l.
    if (someone_idle) {
      ASSERT_EQ(helpers[j], seq[j].agents - 1);
    }
  }
  // Every agent of F helps while some object needs help: total helpers = min(|F|, demand).
  int demand = 0, given = 0;
  for (std::size_t j = 0; j < seq.size(); ++j) {
    demand += seq[j].agents - 1;
    given += helpers[j];
  }
  ASSERT_EQ(given, std::min(static_cast<int>(f.size()), demand));
  // With a feasible sequence, s_1 gets all the help it needs at once (Theorem 2's first step).
  if (!seq.empty() && is_feasible(seq, n)) {
    ASSERT_EQ(helpers[0], seq[0].agents - 1);
  }
}

TEST(LoadBalancing, EveryFreeAgentComputesTheSameBoundedAssignment) {
  for_each_instance([](int n, const std::vector<ConcurrentObject>& l) {
    const auto sorted = find_feasible_sequence(l, n).sequence;
    check_load_balancing(sorted, n);
    check_load_balancing(l, n);  // Load-balancing is defined on any order of L.
  });
}

}  // namespace
}  // namespace sortcheck::testing
