/// Every property can fail: a broken strategy, scenario or state makes the checker find
/// the counterexample.

#include <gtest/gtest.h>

#include "checker/path.hpp"
#include "properties/deadlock.hpp"
#include "properties/invariants.hpp"
#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

using namespace sortcheck::model;
using checker::Verdict;

/// A deliberately broken strategy set, defined here alone: base, except that a finder
/// accepts every will-help, even beyond the n_i - 1 partners it needs.
struct AcceptEveryone : Base {
  static constexpr std::string_view name = "test-accept-everyone";
  static constexpr std::string_view summary = "broken: accepts every will-help";
  static PartnerChoice select_partners(const LocalView&, std::span<const Offer> offers, int) {
    return {nearest_sets(offers, static_cast<int>(offers.size())), "everyone"};
  }
};
static_assert(StrategySet<AcceptEveryone>);

/// Broken the other way: like priority without its "strictly higher" rule, a waiting
/// helper leaves its object for any other request it holds (docs/model.md "Priority").
struct FickleHelpers : Base {
  static constexpr std::string_view name = "test-fickle-helpers";
  static constexpr std::string_view summary = "broken: waiting helpers leave for any request";
  static bool when_help(const LocalView& me) {
    return Base::when_help(me) || (is_waiting(me.phase) && !me.finder);
  }
};
static_assert(StrategySet<FickleHelpers>);

/// Broken: nobody ever offers help, so finders wait whenever they found their objects.
struct NeverHelp : Base {
  static constexpr std::string_view name = "test-never-help";
  static constexpr std::string_view summary = "broken: when-help never accepts";
  static bool when_help(const LocalView&) { return false; }
};
static_assert(StrategySet<NeverHelp>);

/// Adding a set is one definition plus one entry in a registry list.
using TestStrategySets = StrategyList<Base, AcceptEveryone, FickleHelpers, NeverHelp>;

[[nodiscard]] StrategyTable test_strategy(std::string_view name) {
  for (const auto& t : TestStrategySets::tables)
    if (t.name == name) return t;
  throw std::logic_error("no such test strategy");
}

TEST(Registry, EveryRegisteredSetIsFoundByName) {
  for (const auto& t : AllStrategySets::tables) {
    const auto found = find_strategy(t.name);
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(found->name, t.name);
  }
  EXPECT_FALSE(find_strategy("no-such-set").has_value());
}

TEST(Deadlock, PaperSection4DeadlocksUnderBaseInBothSemantics) {
  for (const auto semantics : {Semantics::Sync, Semantics::Async}) {
    const auto m = example_model("paper-section4", semantics, *find_strategy("base"));
    const auto r = check(m, "deadlock");
    ASSERT_EQ(r.verdict, Verdict::Violated);
    const auto path = checker::replay_indices(m, r.path);
    ASSERT_TRUE(path.has_value());
    EXPECT_TRUE(properties::is_paper_deadlock(path->states.back()));
  }
}

TEST(Deadlock, SmallObjectsAndASingleLargeObjectNeverDeadlock) {
  for (const auto* example : {"small-objects", "single-large"})
    for (const auto semantics : {Semantics::Sync, Semantics::Async})
      EXPECT_EQ(
          check(example_model(example, semantics, *find_strategy("base")), "safety,deadlock,stuck")
              .verdict,
          Verdict::Holds)
          << example;
}

TEST(Stuck, PaperDeadlockIsAlsoStuck) {
  const auto m = example_model("paper-section4", Semantics::Sync, *find_strategy("base"));
  const auto r = check(m, "stuck");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "stuck");
  const auto path = checker::replay_indices(m, r.path);
  EXPECT_FALSE(m.is_valid_end(path->states.back()));
}

TEST(Safety, ChannelOverflowIsReportedNotDropped) {
  const auto m = example_model("paper-section4", Semantics::Sync, *find_strategy("base"),
                               /*latency=*/1, /*inbox=*/1);
  const auto r = check(m, "safety");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "safety_channel_bound");
}

TEST(Safety, AcceptingTooManyPartnersIsCaught) {
  // In feasible-3-2 under sync, r3 and r4 both offer to r2, whose o2 needs one partner.
  const auto m =
      example_model("feasible-3-2", Semantics::Async, test_strategy("test-accept-everyone"));
  const auto r = check(m, "safety");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "safety_groups_within_need");
}

/// A reachable state of paper-section4 (sync) at time `t`.
WorldState reachable(const ObjectSortingModel& m, int t) {
  std::vector<WorldState> init;
  m.init_states(init);
  WorldState s = init.front();
  for (int i = 0; i < t; ++i) s = m.next_state(s, {.kind = ActionKind::Tick});
  return s;
}

TEST(Safety, InvariantPredicatesHoldOnReachableStatesAndFailOnBrokenOnes) {
  const auto m = example_model("small-objects", Semantics::Sync, *find_strategy("base"));
  WorldState carried = reachable(m, 1);  // r2 found small o2 at t=0 and carries it.
  ASSERT_EQ(carried.objects[1].status, ObjectStatus::Carried);
  EXPECT_TRUE(properties::group_complete_to_move(m, carried));
  EXPECT_TRUE(properties::group_members_at_object(m, carried));
  WorldState broken = carried;
  broken.agents[1].phase = Phase::Returning;  // The object moves with nobody.
  EXPECT_FALSE(properties::group_complete_to_move(m, broken));
  broken = carried;
  broken.agents[1].pos = {2, 1};  // A carrier away from its object.
  EXPECT_FALSE(properties::group_members_at_object(m, broken));

  const auto p4 = example_model("paper-section4", Semantics::Sync, *find_strategy("base"));
  WorldState offered = reachable(p4, 4);  // r3 and r4 in I-REPLY, will-help in flight.
  ASSERT_EQ(offered.agents[2].phase, Phase::IReply);
  EXPECT_TRUE(properties::reply_exchange_open(p4, offered));
  offered.in_flight.clear();  // A lost will-help leaves r3 waiting forever.
  EXPECT_FALSE(properties::reply_exchange_open(p4, offered));
}

TEST(Termination, TheSection4DeadlockNeverFinishes) {
  const auto m = example_model("paper-section4", Semantics::Sync, *find_strategy("base"));
  const auto r = check(m, "termination");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "termination");
  EXPECT_FALSE(r.cycle_start.has_value());  // It ends in the deadlock, not in a cycle.
}

TEST(Termination, HelpersThatLeaveForAnyRequestLivelock) {
  const auto m =
      example_model("paper-section4", Semantics::Sync, test_strategy("test-fickle-helpers"));
  const auto r = check(m, "termination");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  ASSERT_TRUE(r.cycle_start.has_value());
  // The lasso replays, and its cycle returns to the state where it starts.
  const auto path = checker::replay_indices(m, r.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->states[*r.cycle_start], path->states.back());
  EXPECT_LT(*r.cycle_start + 1, path->states.size());
}

TEST(Termination, HoldsWhereEveryRunFinishes) {
  for (const char* s : {"detection", "priority", "feasible"}) {
    const auto m = example_model("paper-section4", Semantics::Sync, *find_strategy(s));
    EXPECT_EQ(check(m, "termination").verdict, Verdict::Holds) << s;
  }
  const auto bounded = example_model("feasible-3-2", Semantics::Async, *find_strategy("base"));
  EXPECT_EQ(check(bounded, "termination", {.max_states = 1000}).verdict, Verdict::Incomplete);
}

/// Two agents on a 3x1 strip: r1 finds o1 (n=2) at once, r2 finds o2 (n=2) a unit later.
constexpr const char* staggered_finds = R"(
name = "staggered-finds"
[area]
width = 3
height = 1
[[agent]]
subarea = [0, 0, 0, 0]
[[agent]]
subarea = [1, 0, 2, 0]
[[object]]
at = [0, 0]
to = [1, 0]
agents = 2
[[object]]
at = [2, 0]
to = [1, 0]
agents = 2
)";

[[nodiscard]] ObjectSortingModel timed_model(const model::Scenario& scenario,
                                             const StrategyTable& strategy,
                                             Semantics semantics = Semantics::Sync,
                                             int latency = 1) {
  return ObjectSortingModel(World(scenario), strategy,
                            {.semantics = semantics, .latency = latency, .monitors = true});
}

TEST(Fact1, HoldsOnTheSection4DeadlockWhoseObjectsWereFoundTogether) {
  for (const int latency : {1, 2}) {
    const auto m = timed_model(config::load_scenario(example_path("paper-section4")),
                               *find_strategy("base"), Semantics::Sync, latency);
    EXPECT_EQ(check(m, "fact1").verdict, Verdict::Holds) << latency;
  }
}

TEST(Fact1, FailsWhenAgentsThatNeverHelpDeadlockOnObjectsFoundApart) {
  const auto scenario = config::parse_scenario(staggered_finds, "staggered.toml");
  EXPECT_EQ(check(timed_model(scenario, *find_strategy("base")), "fact1,deadlock").verdict,
            Verdict::Holds);  // r2 helps r1 first, as when-help says.
  const auto r = check(timed_model(scenario, test_strategy("test-never-help")), "fact1");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "fact1");
}

TEST(Fact1, UnderAsyncHoldsOnConcurrentFindsAndFailsWhereAHelpWasAnsweredBeforeTheOtherFind) {
  const auto data = [](const char* name) {
    return config::load_scenario(std::string(SORTCHECK_TESTS_DATA_DIR) + "/" + name + ".toml");
  };
  // Two finders that find at once: the deadlock is of concurrent finds.
  const auto pair = timed_model(data("two-on-a-line"), *find_strategy("base"), Semantics::Async);
  EXPECT_EQ(check(pair, "fact1").verdict, Verdict::Holds);
  EXPECT_EQ(check(pair, "fact1,deadlock").property, "deadlock");
  // On the line of three the middle agent may answer r1's help before r3 finds its object,
  // a delay between receiving and acting that sync's time unit has not (Fact 1 holds there).
  const auto line = data("three-on-a-line");
  EXPECT_EQ(check(timed_model(line, *find_strategy("base")), "fact1").verdict, Verdict::Holds);
  const auto r = check(timed_model(line, *find_strategy("base"), Semantics::Async), "fact1");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "fact1_concurrent");
  EXPECT_EQ(r.stats.depth, 10u);
  EXPECT_EQ(r.stats.states, 4602u);
}

TEST(Lemma1, HoldsWithUnitLatencyAndFailsWhenMessagesTakeTwoUnits) {
  const auto scenario = config::load_scenario(example_path("single-large"));
  EXPECT_EQ(check(timed_model(scenario, *find_strategy("base")), "lemma1").verdict, Verdict::Holds);
  const auto r = check(timed_model(scenario, *find_strategy("base"), Semantics::Sync, 2), "lemma1");
  ASSERT_EQ(r.verdict, Verdict::Violated);  // docs/findings.md "Timed claims".
  EXPECT_EQ(r.stats.depth, 8u);
}

TEST(Theorem1, HoldsUnderDetectionAndFailsWhenMessagesTakeThreeUnits) {
  const auto p4 = config::load_scenario(example_path("paper-section4"));
  for (const char* s : {"base", "detection"})
    EXPECT_EQ(check(timed_model(p4, *find_strategy(s)), "theorem1,termination").verdict,
              s == std::string_view("base") ? Verdict::Violated : Verdict::Holds)
        << s;  // base: theorem1 holds, but its deadlock never terminates.
  EXPECT_EQ(check(timed_model(p4, *find_strategy("base")), "theorem1").verdict, Verdict::Holds);
  const auto single = config::load_scenario(example_path("single-large"));
  const auto r =
      check(timed_model(single, *find_strategy("detection"), Semantics::Sync, 3), "theorem1");
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "theorem1");
}

TEST(Theorem1, UnderAsyncAWaitingAgentsOwnTimeRunsAhead) {
  const auto single = config::load_scenario(example_path("single-large"));
  const auto r = check(timed_model(single, *find_strategy("base"), Semantics::Async), "theorem1");
  ASSERT_EQ(r.verdict, Verdict::Violated);  // docs/findings.md "Timed claims".
}

TEST(Theorem2, FeasibleAvoidsDeadlockOnAFeasibleLUnderSyncWhereBaseDoesNot) {
  // paper-section4: L = {o1, o2} with n = 3, 3 and N = 4 has the feasible sequence o1, o2.
  const auto base =
      check(example_model("paper-section4", Semantics::Sync, *find_strategy("base")), "theorem2");
  ASSERT_EQ(base.verdict, Verdict::Violated);
  EXPECT_EQ(base.property, "theorem2");
  for (const int latency : {1, 2})
    EXPECT_EQ(
        check(example_model("paper-section4", Semantics::Sync, *find_strategy("feasible"), latency),
              "theorem2")
            .verdict,
        Verdict::Holds);
  // infeasible-4-4's L has no feasible sequence: its base deadlock is not the theorem's case.
  EXPECT_EQ(
      check(example_model("infeasible-4-4", Semantics::Sync, *find_strategy("base")), "theorem2")
          .verdict,
      Verdict::Holds);
}

TEST(ReductionAudit, BrokenStrategiesGetTheUnreducedVerdicts) {
  // Partial-order reduction must stay sound for the strategies users write, broken ones
  // included: a select-partner that takes more than its slots turns off the rules that
  // trust it, and the verdicts of every property group agree with the unreduced search.
  EXPECT_FALSE(model::partners_within_slots(test_strategy("test-accept-everyone")));
  for (const auto& t : AllStrategySets::tables) EXPECT_TRUE(model::partners_within_slots(t));
  int compared = 0;
  for (const char* example : {"small-objects", "single-large", "paper-section4"}) {
    for (const char* strategy :
         {"test-accept-everyone", "test-fickle-helpers", "test-never-help"}) {
      const auto m = example_model(example, Semantics::Async, test_strategy(strategy));
      for (const char* group : {"safety", "deadlock", "stuck", "termination"}) {
        const auto sel = properties::select(group);
        const std::span<const properties::Property> props(sel.properties);
        const auto full = checker::explore(m, props, {.max_states = 20'000});
        if (full.verdict == Verdict::Incomplete) continue;
        const auto reduced =
            checker::explore(m, props, {.max_states = 20'000, .reduce = checker::Reduction::Por});
        EXPECT_EQ(reduced.verdict, full.verdict) << example << " " << strategy << " " << group;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 12);
}

}  // namespace
}  // namespace sortcheck::testing
