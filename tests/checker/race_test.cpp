/// The counterexample race (checker/race.hpp): a depth-first worker beside the parallel
/// BFS. Its counterexample is reported only when the BFS has none, is replayed, and is
/// marked as not the shortest; the BFS's own verdicts and counts are untouched.

#include <gtest/gtest.h>

#include <array>
#include <span>

#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counter;
using testing::DeepNeedle;
using testing::GridWalk;

bool below_top(const DeepNeedle& m, const DeepNeedle::State& s) { return s.a < m.top; }
bool never(const Counter&, const Counter::State&) { return false; }

const CheckOptions racing{.threads = 2, .race_seconds = 20};

TEST(Race, TheWorkersCounterexampleWinsWhereBreadthFirstCannotReachItsDepth) {
  const DeepNeedle needle{.top = 40};
  const std::array props{
      Property<DeepNeedle>{"below_top", "test", Expectation::Always, &below_top}};
  const auto r = explore(needle, std::span<const Property<DeepNeedle>>(props), racing);
  ASSERT_EQ(r.verdict, Verdict::Violated) << stop_name(r.stop);
  EXPECT_EQ(r.property, "below_top");
  ASSERT_TRUE(r.race.has_value());
  EXPECT_EQ(r.race->found_by, Finder::Dfs);
  EXPECT_LT(r.race->bfs_depth, 40u);  // The BFS had not got there: it was cancelled.
  ASSERT_TRUE(r.race->first_found_seconds.has_value());
  EXPECT_EQ(r.race->steps, r.path.size() - 1);
  const auto path = replay_indices(needle, r.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_FALSE(below_top(needle, path->states.back()));
  EXPECT_EQ(r.path.size(), 1u + 40);  // 40 advances: the shortest too, here.
}

TEST(Race, BreadthFirstStillGivesTheShortestWhenItFindsOne) {
  const Counter counter{.n = 10, .stop = 7};
  const std::array props{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  const auto seq = explore(counter, std::span<const Property<Counter>>(props));
  ASSERT_EQ(seq.verdict, Verdict::Violated);
  const auto r = explore(counter, std::span<const Property<Counter>>(props), racing);
  ASSERT_EQ(r.verdict, Verdict::Violated);
  ASSERT_TRUE(r.race.has_value());
  EXPECT_EQ(r.race->found_by, Finder::Bfs);
  EXPECT_EQ(r.path.size(), seq.path.size());
}

TEST(Race, AHoldsKeepsTheParallelSearchsCounts) {
  const GridWalk walk{.width = 300, .height = 200};
  const auto plain = explore(walk, std::span<const Property<GridWalk>>{}, {.threads = 2});
  const auto r = explore(walk, std::span<const Property<GridWalk>>{}, racing);
  ASSERT_EQ(r.verdict, Verdict::Holds);
  EXPECT_EQ(r.stats.states, plain.stats.states);
  EXPECT_EQ(r.stats.transitions, plain.stats.transitions);
  ASSERT_TRUE(r.race.has_value());
  EXPECT_FALSE(r.race->found_by.has_value());
}

TEST(Race, ABoundStillCutsTheSearchWithoutACounterexample) {
  const DeepNeedle needle{.top = 40};
  const auto r = explore(needle, std::span<const Property<DeepNeedle>>{},
                         {.max_states = 50'000, .threads = 2, .race_seconds = 20});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::MaxStates);
}

}  // namespace
}  // namespace sortcheck::checker
