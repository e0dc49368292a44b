/// The schemes' verdicts on the paper's examples (Lin & Hsu §4, issue acceptance), and the
/// findings of docs/findings.md kept as tests named for what they show.

#include <gtest/gtest.h>

#include "checker/path.hpp"
#include "properties/deadlock.hpp"
#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

using namespace sortcheck::model;
using checker::Verdict;

const char* const section4_examples[] = {"paper-section4", "infeasible-4-4"};

TEST(Schemes, BaseDeadlocksOnTheSection4ExamplesUnderSync) {
  for (const char* e : section4_examples) {
    const auto r =
        check(example_model(e, Semantics::Sync, *find_strategy("base")), "safety,deadlock,stuck");
    EXPECT_EQ(r.verdict, Verdict::Violated) << e;
    EXPECT_EQ(r.property, "deadlock") << e;
  }
}

TEST(Schemes, PriorityAndFeasibleNeverDeadlockOnTheSection4ExamplesUnderSync) {
  for (const char* e : section4_examples)
    for (const char* s : {"priority", "feasible"})
      for (const int latency : {1, 2}) {
        const auto r = check(example_model(e, Semantics::Sync, *find_strategy(s), latency),
                             "safety,deadlock,stuck");
        EXPECT_EQ(r.verdict, Verdict::Holds) << e << " " << s << " latency " << latency;
      }
}

TEST(Schemes, DetectionReachesThePaperDeadlockByDesignAndBreaksIt) {
  for (const char* e : section4_examples) {
    for (const auto mode : {DetectionMode::Timeout, DetectionMode::Probe}) {
      auto scenario = config::load_scenario(example_path(e));
      const ObjectSortingModel m(World(std::move(scenario)), *find_strategy("detection"),
                                 {.semantics = Semantics::Sync, .readings = {.detection = mode}});
      const auto reached = check(m, "deadlock");
      EXPECT_EQ(reached.verdict, Verdict::Violated) << e;
      const auto broken = check(m, "safety,stuck");
      EXPECT_EQ(broken.verdict, Verdict::Holds) << e;
      EXPECT_FALSE(broken.end_path.empty()) << e << ": the task can finish";
    }
  }
}

/// docs/findings.md, "feasible under async": r4 answers the only help it has received,
/// r2's, before r1's arrives; then L = {o1, o2} has a feasible sequence, so the finders
/// wait, and nobody is left to help. Lin & Hsu §4.3 assumes every agent of F knows L.
TEST(Findings, FeasibleIsStuckUnderAsyncWhenOneHelpArrivesLate) {
  const auto m = example_model("paper-section4", Semantics::Async, *find_strategy("feasible"));
  const auto r = check(m, "safety,stuck");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "stuck");
  EXPECT_EQ(r.stats.states, 691806u);
  EXPECT_EQ(r.stats.depth, 20u);
  const auto path = checker::replay_indices(m, r.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(properties::is_paper_deadlock(path->states.back()));
}

/// docs/findings.md, "priority under async": the paper's deadlock configuration (every
/// agent waiting, nothing in flight) is reachable, but under priority a waiting agent that
/// holds a higher-priority help still leaves, so the state is not stuck.
TEST(Findings, PriorityReachesThePaperDeadlockConfigurationUnderAsyncButMovesOn) {
  const auto m = example_model("paper-section4", Semantics::Async, *find_strategy("priority"));
  const auto r = check(m, "deadlock");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.stats.states, 764985u);
  const auto path = checker::replay_indices(m, r.path);
  ASSERT_TRUE(path.has_value());
  std::vector<std::pair<Action, WorldState>> next;
  m.successors(path->states.back(), next);
  EXPECT_TRUE(std::any_of(next.begin(), next.end(),
                          [&](const auto& n) { return !(n.second == path->states.back()); }));
}

/// docs/findings.md, "The 4x2 family under every reading": Fact 1 ("a deadlock is caused by
/// large objects found at the same time") holds on the 4x2 family for every set but
/// priority read finder-only, not beyond it. On the five-columns family with three objects
/// (examples/families/columns-5x3-three.toml, 23,296 scenarios) it fails for priority on 5
/// and feasible on 1; these are the smallest, as the sweep wrote them.
TEST(Findings, FactOneFailsForPriorityAndFeasibleOnFiveColumnsWithThreeObjects) {
  const struct {
    const char* file;
    const char* fails;
    std::uint64_t states;
  } cases[] = {{"columns-three-priority-fact1", "priority", 15},
               {"columns-three-feasible-fact1", "feasible", 42}};
  for (const auto& c : cases) {
    const auto scenario =
        config::load_scenario(std::string(SORTCHECK_TESTS_DATA_DIR) + "/" + c.file + ".toml");
    for (const char* s : {"base", "detection", "priority", "feasible"}) {
      const auto m =
          config::configure(scenario, {.strategy = s, .semantics = "sync", .properties = "fact1"})
              .build();
      const auto r = check(m, "fact1");
      if (std::string(s) == c.fails) {
        EXPECT_EQ(r.verdict, Verdict::Violated) << c.file << " " << s;
        EXPECT_EQ(r.property, "fact1") << c.file;
        EXPECT_EQ(r.stats.states, c.states) << c.file;
      } else {
        EXPECT_EQ(r.verdict, Verdict::Holds) << c.file << " " << s;
      }
    }
  }
}

TEST(TimedClaims, OnAModelBuiltWithoutMonitorsAreAnInternalErrorNotACrash) {
  // example_model() builds without the monitors, as a caller that skips configure()'s
  // property selection would; the claim must say so rather than read what is not there.
  const auto m = example_model("paper-section4", Semantics::Sync, *find_strategy("base"));
  for (const char* claim : {"fact1", "lemma1", "theorem1"}) {
    const auto r = check(m, claim);
    EXPECT_EQ(r.stop, checker::Stop::InternalError) << claim;
    EXPECT_NE(r.verdict, Verdict::Holds) << claim;
  }
}

}  // namespace
}  // namespace sortcheck::testing
