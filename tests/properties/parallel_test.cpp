/// The parallel BFS (CheckOptions::threads) on the real model: the verdicts and state
/// counts of the sequential search on complete searches, with and without reduction, and
/// a shortest counterexample that replays on the paper's §4 deadlock.

#include <gtest/gtest.h>

#include <string>

#include "checker/path.hpp"
#include "properties/deadlock.hpp"
#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

using checker::Verdict;
using model::find_strategy;

TEST(Parallel, CompleteSearchesKeepTheSequentialVerdictAndCounts) {
  for (const char* example : {"small-objects", "single-large"}) {
    const auto m = example_model(example, Semantics::Async, *find_strategy("base"));
    for (const bool reduce : {false, true}) {
      const std::string props = "safety,deadlock,stuck,termination";
      const auto seq =
          check(m, props, {.reduce = reduce ? checker::Reduction::Por : checker::Reduction::None});
      ASSERT_NE(seq.verdict, Verdict::Incomplete) << example;
      EXPECT_EQ(seq.stats.reduced, reduce) << example;
      for (const unsigned t : {2u, 4u}) {
        const auto r = check(
            m, props,
            {.reduce = reduce ? checker::Reduction::Por : checker::Reduction::None, .threads = t});
        EXPECT_EQ(r.verdict, seq.verdict) << example << " reduce " << reduce << " threads " << t;
        EXPECT_EQ(r.stats.states, seq.stats.states) << example << " " << reduce << " " << t;
        EXPECT_EQ(r.stats.transitions, seq.stats.transitions) << example << " " << reduce;
        EXPECT_EQ(r.stats.depth, seq.stats.depth) << example << " " << reduce << " " << t;
        EXPECT_EQ(r.end_path.size(), seq.end_path.size()) << example << " " << reduce;
        EXPECT_TRUE(checker::replay_indices(m, r.end_path).has_value()) << example;
      }
    }
  }
}

TEST(Parallel, Section4DeadlockIsAShortestCounterexampleThatReplays) {
  // The sequential search's depth is pinned (pinned_counts_test, findings_test): 20 steps.
  const auto m = example_model("paper-section4", Semantics::Async, *find_strategy("base"));
  for (const unsigned t : {2u, 4u}) {
    const auto r = check(m, "deadlock", {.reduce = checker::Reduction::Por, .threads = t});
    ASSERT_EQ(r.verdict, Verdict::Violated) << t;
    EXPECT_EQ(r.property, "deadlock");
    EXPECT_EQ(r.stats.depth, 20u) << t;
    ASSERT_EQ(r.path.size(), 1u + 20) << t;
    const auto path = checker::replay_indices(m, r.path);
    ASSERT_TRUE(path.has_value()) << t;
    EXPECT_TRUE(properties::is_paper_deadlock(path->states.back())) << t;
  }
}

}  // namespace
}  // namespace sortcheck::testing
