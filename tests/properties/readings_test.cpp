/// The readings of the paper's open rules (model/readings.hpp): each variant changes a
/// verdict or a trace on a scenario where the rule matters, and its default is the model's
/// original reading (the pinned counts of pinned_counts_test.cpp run under the defaults).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <unordered_set>

#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

using checker::Verdict;

/// Five 1x3 columns, three objects needing 4 agents each (issue 8): r5 still holds the help
/// of an object already delivered when it decides.
constexpr const char* five_columns = R"(
name = "five-columns"
[area]
width = 5
height = 3
[[agent]]
subarea = [0, 0, 0, 2]
[[agent]]
subarea = [1, 0, 1, 2]
[[agent]]
subarea = [2, 0, 2, 2]
[[agent]]
subarea = [3, 0, 3, 2]
[[agent]]
subarea = [4, 0, 4, 2]
[[object]]
at = [3, 0]
to = [2, 2]
agents = 4
[[object]]
at = [4, 0]
to = [2, 2]
agents = 4
[[object]]
at = [2, 1]
to = [2, 2]
agents = 4
)";

[[nodiscard]] model::Readings reading(std::initializer_list<const char*> variants) {
  model::Readings r;
  for (const std::string kv : variants) {
    const auto eq = kv.find('=');
    EXPECT_EQ(model::set_variant(r, kv.substr(0, eq), kv.substr(eq + 1)), "") << kv;
  }
  return r;
}

[[nodiscard]] ObjectSortingModel model_of(const model::Scenario& scenario, const char* strategy,
                                          const model::Readings& readings) {
  return ObjectSortingModel(model::World(scenario), *model::find_strategy(strategy),
                            {.semantics = Semantics::Sync, .readings = readings});
}
[[nodiscard]] ObjectSortingModel model_of(const char* toml, const char* strategy,
                                          const model::Readings& readings) {
  return model_of(config::parse_scenario(toml, "test"), strategy, readings);
}

/// The §4 layout with o1 at (2,0) and o2 at (1,1), both n = 3 (the 4x2 family's scenario
/// 203): the helpers of r2 and r3 are waiting agents that must leave.
[[nodiscard]] model::Scenario crossed_quadrants() {
  auto s = config::load_scenario(example_path("paper-section4"));
  s.objects = {{.at = {2, 0}, .to = {0, 1}, .agents = 3},
               {.at = {1, 1}, .to = {0, 1}, .agents = 3}};
  return s;
}

/// The §4 example under sync; `monitors` for the timed claims.
[[nodiscard]] ObjectSortingModel section4(const char* strategy, const model::Readings& readings,
                                          bool monitors = false) {
  auto scenario = config::load_scenario(example_path("paper-section4"));
  return ObjectSortingModel(
      model::World(std::move(scenario)), *model::find_strategy(strategy),
      {.semantics = Semantics::Sync, .readings = readings, .monitors = monitors});
}

TEST(Readings, CatalogueListsEveryVariantWithItsDefaultFirst) {
  const model::Readings defaults;
  std::vector<std::string> keys;
  for (const auto& v : model::variant_catalogue()) {
    keys.emplace_back(v.key);
    ASSERT_GE(v.values.size(), 2u) << v.key;
    EXPECT_EQ(model::variant_value(defaults, v.key), v.values.front()) << v.key;
    EXPECT_FALSE(v.passage.empty()) << v.key;
    EXPECT_FALSE(v.applies.empty()) << v.key;
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"detection", "delivery", "timer", "recovery",
                                            "priority-leave", "stale-help", "leave", "nested-leave",
                                            "module-order", "feasible-l", "sorted-sequence",
                                            "travel-slack"}));
  EXPECT_TRUE(model::non_default_readings(defaults).empty());
}

TEST(Readings, UnknownKeysAndValuesAreNamed) {
  model::Readings r;
  EXPECT_NE(model::set_variant(r, "colour", "red").find("unknown variant 'colour'"),
            std::string::npos);
  EXPECT_NE(model::set_variant(r, "stale-help", "never").find("unknown value 'never'"),
            std::string::npos);
  EXPECT_NE(model::set_variant(r, "travel-slack", "9").find("0..8"), std::string::npos);
  EXPECT_NE(model::set_variant(r, "travel-slack", "1x").find("not a number"), std::string::npos);
  EXPECT_EQ(r, model::Readings{});  // A refused value changes nothing.
  EXPECT_EQ(model::set_variant(r, "travel-slack", "2"), "");
  EXPECT_EQ(model::non_default_readings(r), std::vector<std::string>{"travel-slack=2"});
}

TEST(Readings, ScenarioFilesCarryTheirReading) {
  const std::string toml = std::string(five_columns) +
                           "[variants]\npriority-leave = \"finder-only\"\ntravel-slack = 1\n";
  const auto s = config::parse_scenario(toml, "test");
  EXPECT_EQ(s.readings, reading({"priority-leave=finder-only", "travel-slack=1"}));
  // Written back, the file keeps it.
  EXPECT_EQ(config::parse_scenario(config::scenario_toml(s, ""), "again").readings, s.readings);
  EXPECT_THROW((void)config::parse_scenario(
                   std::string(five_columns) + "[variants]\nstale-help = \"sometimes\"\n", "test"),
               config::ScenarioError);
}

TEST(Readings, PriorityLeaveFinderOnlyGetsStuckWhereAnyWaitingAgentMayLeave) {
  // Lin & Hsu §4.2: "An agent in (I-)WAITING state also can offer help if it is not the
  // agent having found the highest priority object."
  const auto any = check(model_of(crossed_quadrants(), "priority", {}), "safety,stuck");
  EXPECT_EQ(any.verdict, Verdict::Holds);
  EXPECT_EQ(any.stats.states, 41u);
  const auto finders =
      check(model_of(crossed_quadrants(), "priority", reading({"priority-leave=finder-only"})),
            "safety,stuck");
  EXPECT_EQ(finders.verdict, Verdict::Violated);
  EXPECT_EQ(finders.property, "stuck");
  EXPECT_EQ(finders.stats.states, 16u);
}

TEST(Readings, StaleHelpIsWhatMakesFeasibleStuckOnFiveColumns) {
  const auto keep = check(model_of(five_columns, "feasible", {}), "safety,stuck,termination");
  EXPECT_EQ(keep.verdict, Verdict::Violated);
  EXPECT_EQ(keep.property, "stuck");
  const auto expire = check(model_of(five_columns, "feasible", reading({"stale-help=expire"})),
                            "safety,stuck,termination");
  EXPECT_EQ(expire.verdict, Verdict::Holds);
  EXPECT_EQ(expire.stats.states, 165u);
}

TEST(Readings, FeasibleOnTheObjectsFoundTogetherIsNotStuckOnFiveColumns) {
  // Lin & Hsu §4.3 works on L_t, the objects found at time t.
  const auto lt = check(model_of(five_columns, "feasible", reading({"feasible-l=found-together"})),
                        "safety,stuck,termination");
  EXPECT_EQ(lt.verdict, Verdict::Holds);
  EXPECT_EQ(lt.stats.states, 165u);
  // Async has no common clock: the reading is refused there.
  EXPECT_THROW(ObjectSortingModel(model::World(config::parse_scenario(five_columns, "test")),
                                  *model::find_strategy("feasible"),
                                  {.semantics = Semantics::Async,
                                   .readings = reading({"feasible-l=found-together"})}),
               std::invalid_argument);
}

TEST(Readings, AKeptSequenceIsWorkedInItsOrder) {
  // Lin & Hsu §4.3: "The sorted sequence is kept by all agents till all objects in L are
  // moved". Kept, the agents follow one order: fewer interleavings of who helps whom.
  const auto lt = reading({"feasible-l=found-together"});
  const auto kept = reading({"feasible-l=found-together", "sorted-sequence=kept"});
  const auto resorted = check(model_of(five_columns, "feasible", lt), "safety,stuck,termination");
  const auto one_order =
      check(model_of(five_columns, "feasible", kept), "safety,stuck,termination");
  EXPECT_EQ(resorted.verdict, Verdict::Holds);
  EXPECT_EQ(one_order.verdict, Verdict::Holds);
  EXPECT_EQ(resorted.stats.states, 165u);
  EXPECT_EQ(one_order.stats.states, 47u);
  // A kept sequence is L_t's: without found-together there is none to keep.
  EXPECT_THROW((void)model_of(five_columns, "feasible", reading({"sorted-sequence=kept"})),
               std::invalid_argument);
}

TEST(Readings, ALeaverThatKeepsItsPlaceChangesThePriorityRun) {
  // Lin & Hsu §4.2 lets a waiting agent offer help; when it gives up its place is open.
  auto scenario = config::load_scenario(example_path("paper-section4"));
  scenario.objects = {{.at = {0, 0}, .to = {0, 1}, .agents = 2},
                      {.at = {2, 0}, .to = {0, 1}, .agents = 2},
                      {.at = {2, 1}, .to = {0, 1}, .agents = 2}};
  const auto now = check(model_of(scenario, "priority", {}), "safety,stuck,termination");
  const auto later = check(model_of(scenario, "priority", reading({"leave=when-accepted"})),
                           "safety,stuck,termination");
  EXPECT_EQ(now.verdict, Verdict::Holds);
  EXPECT_EQ(later.verdict, Verdict::Holds);
  EXPECT_EQ(now.stats.states, 34u);
  EXPECT_EQ(later.stats.states, 46u);
}

TEST(Readings, SearchFirstDelaysEveryAnswerByAStep) {
  // Lin & Hsu §5: "each agent executes its search, motion and communication modules".
  const auto first = check(section4("base", {}), "safety,deadlock");
  const auto last =
      check(section4("base", reading({"module-order=search-first"})), "safety,deadlock");
  ASSERT_EQ(first.verdict, Verdict::Violated);
  ASSERT_EQ(last.verdict, Verdict::Violated);  // The §4 deadlock either way, found later.
  EXPECT_EQ(first.path.size() + 2, last.path.size());
  EXPECT_EQ(first.stats.states, 7u);
  EXPECT_EQ(last.stats.states, 9u);
}

TEST(Readings, TravelSlackBreaksLemma1UnderDetection) {
  // Lemma 1's 2MTT assumes legs of at most their distance; one more unit per leg is enough.
  const auto exact = check(section4("detection", {}, true), "lemma1");
  EXPECT_EQ(exact.verdict, Verdict::Holds);
  EXPECT_EQ(exact.stats.states, 82u);
  const auto slack = check(section4("detection", reading({"travel-slack=1"}), true), "lemma1");
  EXPECT_EQ(slack.verdict, Verdict::Violated);
  EXPECT_EQ(slack.stats.states, 172u);
  EXPECT_THROW(
      ObjectSortingModel(model::World(config::load_scenario(example_path("paper-section4"))),
                         *model::find_strategy("detection"),
                         {.semantics = Semantics::Async, .readings = reading({"travel-slack=1"})}),
      std::invalid_argument);
}

TEST(Readings, DetectionProbeIsAReadingToo) {
  const auto probe = check(section4("detection", reading({"detection=probe"})), "safety,stuck");
  const auto timeout = check(section4("detection", {}), "safety,stuck");
  EXPECT_EQ(probe.verdict, Verdict::Holds);
  EXPECT_EQ(timeout.verdict, Verdict::Holds);
  EXPECT_NE(probe.stats.states, timeout.stats.states);
}

/// An async model of `scenario` under `strategy` and `readings`.
[[nodiscard]] ObjectSortingModel async_model(model::Scenario scenario, const char* strategy,
                                             const model::Readings& readings) {
  return ObjectSortingModel(model::World(std::move(scenario)), *model::find_strategy(strategy),
                            {.semantics = Semantics::Async, .readings = readings});
}

[[nodiscard]] model::Scenario test_data(const char* name) {
  return config::load_scenario(std::string(SORTCHECK_TESTS_DATA_DIR) + "/" + name + ".toml");
}

/// The §4 example under async after r1 and r2 have found their objects: r3 and r4 each
/// have a help from both finders in flight.
[[nodiscard]] model::WorldState both_found(const ObjectSortingModel& m) {
  std::vector<model::WorldState> init;
  m.init_states(init);
  model::WorldState s = init.front();
  for (const int a : {0, 0, 1, 1})
    s = m.next_state(s, {.kind = model::ActionKind::Step, .agent = static_cast<model::AgentId>(a)});
  return s;
}

TEST(Readings, DeliveryInboxTakesAnAgentsWholeInboxInOneAction) {
  // Lin & Hsu §5, "each agent executes its ... communication module": one step for what
  // has arrived.
  const auto scenario = config::load_scenario(example_path("paper-section4"));
  const auto one = async_model(scenario, "base", {});
  const auto inbox = async_model(scenario, "base", reading({"delivery=inbox"}));
  const model::WorldState s = both_found(one);
  ASSERT_EQ(s.in_flight.size(), 6u);  // help(o1) and help(o2) to each other agent.
  const auto deliveries_to = [&](const ObjectSortingModel& m, model::AgentId to,
                                 model::ActionKind kind) {
    std::vector<model::Action> enabled;
    m.actions(s, enabled);
    return std::count_if(enabled.begin(), enabled.end(),
                         [&](const model::Action& a) { return a.kind == kind && a.agent == to; });
  };
  EXPECT_EQ(deliveries_to(one, 2, model::ActionKind::Deliver), 2);
  EXPECT_EQ(deliveries_to(one, 2, model::ActionKind::Receive), 0);
  EXPECT_EQ(deliveries_to(inbox, 2, model::ActionKind::Deliver), 0);
  EXPECT_EQ(deliveries_to(inbox, 2, model::ActionKind::Receive), 1);
  const auto t = inbox.next_state(s, {.kind = model::ActionKind::Receive, .agent = 2});
  EXPECT_EQ(t.in_flight.size(), 4u);
  EXPECT_TRUE(std::none_of(t.in_flight.begin(), t.in_flight.end(),
                           [](const model::Envelope& e) { return e.to == 2; }));
  ASSERT_EQ(t.held.size(), 2u);  // r3 now holds both helps.
  EXPECT_TRUE(t.held[0].agent == 2 && t.held[0].object == 0);
  EXPECT_TRUE(t.held[1].agent == 2 && t.held[1].object == 1);
}

TEST(Readings, DeliveryInboxAndIdealDetectionAreAsyncReadings) {
  const auto scenario = config::load_scenario(example_path("paper-section4"));
  for (const char* kv : {"delivery=inbox", "detection=ideal"})
    EXPECT_THROW((void)model_of(scenario, "detection", reading({kv})), std::invalid_argument) << kv;
}

TEST(Readings, IdealDetectionDeclaresExactlyWhenNothingElseCanAct) {
  // The oracle's definition, checked on every reachable state independently of the engine's
  // own test: a declaring step (detect bit set, blocked broadcast) occurs only where every
  // enabled action is a waiting agent's step, and then every waiting agent may declare.
  const auto m = async_model(test_data("three-on-a-line"), "detection", reading({"detection=ideal"}));
  std::vector<model::WorldState> frontier;
  m.init_states(frontier);
  std::unordered_set<std::string> seen;
  std::vector<std::uint8_t> bytes;
  int declarations = 0;
  while (!frontier.empty()) {
    const model::WorldState s = std::move(frontier.back());
    frontier.pop_back();
    bytes.clear();
    m.encode(s, bytes);
    if (!seen.emplace(bytes.begin(), bytes.end()).second) continue;
    bool only_waiting_steps = true;
    std::vector<model::Action> declaring;
    m.for_each_successor(s, [&](const model::Action& a, const model::WorldState& t) {
      const bool waiting_step =
          a.kind == model::ActionKind::Step && model::is_waiting(s.agents[a.agent].phase);
      if (!waiting_step) only_waiting_steps = false;
      if (waiting_step && (s.agents[a.agent].scheme.detect & model::kDetected) == 0 &&
          (t.agents[a.agent].scheme.detect & model::kDetected) != 0 && s.in_flight.empty())
        declaring.push_back(a);
      frontier.push_back(t);
    });
    if (declaring.empty()) continue;
    ++declarations;
    EXPECT_TRUE(only_waiting_steps);
  }
  EXPECT_GT(declarations, 0);
  EXPECT_EQ(seen.size(), 34248u);
}

TEST(Readings, CoarseReadingsPinTheirCounts) {
  // Pinned: a change to either reading's semantics shows here.
  struct Case {
    model::Scenario scenario;
    const char* variant;
    std::uint64_t states, transitions;
  };
  const Case cases[] = {
      {test_data("two-objects-one-finder"), "delivery=inbox", 2433, 5479},
      {test_data("two-objects-one-finder"), "detection=ideal", 326, 473},
      {test_data("three-on-a-line"), "detection=ideal", 34248, 125215},
  };
  for (const Case& c : cases) {
    const auto r = check(async_model(c.scenario, "detection", reading({c.variant})),
                         "safety,stuck,termination");
    EXPECT_EQ(r.verdict, Verdict::Holds) << c.variant;
    EXPECT_EQ(r.stats.states, c.states) << c.variant;
    EXPECT_EQ(r.stats.transitions, c.transitions) << c.variant;
  }
}

TEST(Readings, TimerAnyStepGivesTheCountedVerdictsWithFewerStates) {
  // docs/reduction.md "Detection's clock": a waiting agent's counting steps change only its
  // own clock, so collapsing them keeps every untimed verdict. Cases where the counted
  // clock's search completes in well under a second, one violated.
  struct Case {
    model::Scenario scenario;
    const char* detection;
    Verdict verdict;
    std::uint64_t counted_states, any_step_states;
  };
  const Case cases[] = {
      {test_data("two-objects-one-finder"), "detection=timeout", Verdict::Holds, 2488, 1357},
      {test_data("two-objects-one-finder"), "detection=probe", Verdict::Violated, 20949, 8469},
      {config::load_scenario(example_path("single-large")), "detection=timeout", Verdict::Holds,
       241157, 70500},
  };
  for (const Case& c : cases) {
    const auto counted = check(async_model(c.scenario, "detection", reading({c.detection})),
                               "safety,stuck,termination");
    const auto any =
        check(async_model(c.scenario, "detection", reading({c.detection, "timer=any-step"})),
              "safety,stuck,termination");
    EXPECT_EQ(counted.verdict, c.verdict) << c.detection;
    EXPECT_EQ(any.verdict, counted.verdict) << c.detection;
    EXPECT_EQ(any.property, counted.property) << c.detection;
    EXPECT_EQ(counted.stats.states, c.counted_states) << c.detection;
    EXPECT_EQ(any.stats.states, c.any_step_states) << c.detection;
  }
  EXPECT_THROW((void)section4("detection", reading({"timer=any-step"})), std::invalid_argument);
}

TEST(Readings, StaleHelpSubFinDropsTheHelpsOfAFinisherAndChangesNoVerdictHere) {
  // An agent drops the helps it holds from an agent whose sub-fin arrives. On this
  // scenario of the five-columns family it is what feasible's runs meet: the state count
  // moves (25 -> 27), the verdicts of the safety and liveness groups do not. Over the 4x2
  // and five-columns three-object families (25,872 scenarios, sync) it changes no verdict
  // either (docs/findings.md "Readings").
  const auto scenario = test_data("columns-three-stale-subfin");
  std::uint64_t states[2] = {};
  checker::Verdict verdict[2]{};
  for (int r = 0; r < 2; ++r) {
    const auto m = config::configure(
                       scenario, {.strategy = "feasible",
                                  .semantics = "sync",
                                  .variants = {r == 0 ? "stale-help=keep" : "stale-help=sub-fin"},
                                  .properties = "safety,stuck,termination"})
                       .build();
    const auto result = check(m, "safety,stuck,termination");
    states[r] = result.stats.states;
    verdict[r] = result.verdict;
  }
  EXPECT_EQ(states[0], 25u);
  EXPECT_EQ(states[1], 27u);
  EXPECT_EQ(verdict[0], verdict[1]);
}

TEST(Readings, PriorityGetsStuckUnderAsyncWhenAnAgentThatLeftMayNotLeaveAgain) {
  // Lin & Hsu §4.2, "an agent in (I-)WAITING state also can offer help": read as once per
  // leaving (`nested-leave=forbidden`), an agent that left for another object waits there
  // even when a higher-priority object needs it, and priority gets stuck on 72 of the
  // columns-3x3 family's 560 scenarios under async (docs/findings.md "Nested leaving").
  const auto scenario = test_data("columns-3x3-nested-leave");
  const auto run = [&](const char* reading) {
    const auto m = config::configure(scenario, {.strategy = "priority",
                                                .semantics = "async",
                                                .variants = {reading},
                                                .properties = "safety,stuck"})
                       .build();
    return check(m, "safety,stuck");
  };
  const auto allowed = run("nested-leave=allowed");
  EXPECT_EQ(allowed.verdict, Verdict::Holds);
  EXPECT_EQ(allowed.stats.states, 648980u);
  const auto forbidden = run("nested-leave=forbidden");
  ASSERT_EQ(forbidden.verdict, Verdict::Violated);
  EXPECT_EQ(forbidden.property, "stuck");
  EXPECT_EQ(forbidden.stats.depth, 18u);
}

TEST(Readings, DetectionsRecoveryWithFindersOnlyNeverEndsOnSomeScenarios) {
  // Lin & Hsu §3 strategy 5, "the lower priority agents will help the highest": read as
  // finders only, the helpers keep waiting after each detection; on 179 of the 4x2 family's
  // 2,576 scenarios the round repeats for ever (termination fails; never stuck). This is
  // the smallest.
  const auto scenario = test_data("quadrants-recovery-finder-only");
  for (const char* reading : {"recovery=any-waiting", "recovery=finder-only"}) {
    const auto m = config::configure(scenario, {.strategy = "detection",
                                                .semantics = "sync",
                                                .variants = {reading},
                                                .properties = "safety,stuck,termination"})
                       .build();
    const auto r = check(m, "safety,stuck,termination");
    if (std::string(reading) == "recovery=any-waiting") {
      EXPECT_EQ(r.verdict, Verdict::Holds);
      EXPECT_EQ(r.stats.states, 92u);
    } else {
      EXPECT_EQ(r.verdict, Verdict::Violated);
      EXPECT_EQ(r.property, "termination");
      EXPECT_EQ(r.stats.states, 145u);
    }
  }
}

}  // namespace
}  // namespace sortcheck::testing
