/// The termination analysis on small graphs: the light pass (no cycle, every state without
/// successors a valid end) and the full one behind it, each under a memory budget.
#include "checker/termination.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace sortcheck::checker {
namespace {

// 0 -> 1 -> 3, 0 -> 2 -> 3; 3 is the valid end.
const std::vector<Edge> diamond{{0, 1, 0}, {0, 2, 1}, {1, 3, 0}, {2, 3, 0}};
const std::vector<StateId> diamond_end{3};

TEST(Termination, AGraphWithoutCyclesWhoseSinksAreEndsTerminates) {
  const auto r = check_termination(4, diamond, diamond_end);
  EXPECT_FALSE(r.out_of_memory);
  EXPECT_FALSE(r.violation.has_value());
}

TEST(Termination, ASinkThatIsNoEndIsTheFirstStateThatCannotFinish) {
  std::vector<Edge> edges = diamond;
  edges.push_back({2, 4, 1});  // 4: stuck.
  const auto r = check_termination(5, edges, diamond_end);
  ASSERT_TRUE(r.violation.has_value());
  EXPECT_EQ(r.violation->kind, TerminationViolation::Kind::NoWayToEnd);
  EXPECT_EQ(r.violation->state, 4u);
  EXPECT_TRUE(r.violation->tail.empty());
}

TEST(Termination, ACycleEveryStateCanLeaveIsALivelock) {
  std::vector<Edge> edges = diamond;
  edges.push_back({1, 0, 1});  // 0 <-> 1, while both can still reach the end.
  const auto r = check_termination(4, edges, diamond_end);
  ASSERT_TRUE(r.violation.has_value());
  EXPECT_EQ(r.violation->kind, TerminationViolation::Kind::Livelock);
  EXPECT_EQ(r.violation->state, 0u);
  EXPECT_EQ(r.violation->cycle.size(), 2u);
}

TEST(Termination, ACycleWithNoWayOutCannotFinish) {
  const std::vector<Edge> edges{{0, 1, 0}, {1, 2, 0}, {2, 1, 0}, {0, 3, 1}};
  const auto r = check_termination(4, edges, std::vector<StateId>{3});
  ASSERT_TRUE(r.violation.has_value());
  EXPECT_EQ(r.violation->kind, TerminationViolation::Kind::NoWayToEnd);
  EXPECT_EQ(r.violation->state, 1u);
  EXPECT_FALSE(r.violation->cycle.empty());
}

/// Each pass checks its own estimate against the budget: no verdict rather than more memory.
TEST(Termination, EachPassStaysWithinTheBudgetOrGivesNoVerdict) {
  EXPECT_TRUE(check_termination(4, diamond, diamond_end, 0).out_of_memory);
  const std::size_t light = acyclic_check_memory_bytes(4, diamond.size());
  EXPECT_FALSE(check_termination(4, diamond, diamond_end, light).out_of_memory);
  std::vector<Edge> edges = diamond;
  edges.push_back({1, 0, 1});
  ASSERT_LT(light + 4, termination_memory_bytes(4, edges.size()));
  EXPECT_TRUE(check_termination(4, edges, diamond_end, light + 4).out_of_memory);
  EXPECT_TRUE(check_termination(4, edges, diamond_end, termination_memory_bytes(4, edges.size()))
                  .violation.has_value());
}

}  // namespace
}  // namespace sortcheck::checker

namespace sortcheck::checker {
namespace {

/// A stop asked for (a time limit, an interrupt) ends either pass without a verdict.
TEST(Termination, AStopEndsEitherPassWithoutAVerdict) {
  int asked = 0;
  const auto r = check_termination(4, diamond, diamond_end, SIZE_MAX, [&] { return ++asked > 0; });
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.violation.has_value());
  std::vector<Edge> edges = diamond;
  edges.push_back({1, 0, 1});  // The light pass fails: the full one runs, and is stopped.
  asked = 0;
  const auto full = check_termination(4, edges, diamond_end, SIZE_MAX, [&] { return ++asked > 1; });
  EXPECT_TRUE(full.stopped);
  EXPECT_FALSE(full.violation.has_value());
}

}  // namespace
}  // namespace sortcheck::checker
