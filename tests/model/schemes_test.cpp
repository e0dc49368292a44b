/// The deadlock-handling schemes of Lin & Hsu §4 inside the engine: what detection,
/// priority and feasible make agents do, tick by tick on the paper's examples, and the
/// strategies' pure decisions.

#include <gtest/gtest.h>

#include "model/scheme_context.hpp"
#include "tests/model/model_fixture.hpp"

namespace sortcheck::testing {
namespace {

[[nodiscard]] ObjectSortingModel example(const std::string& name, const std::string& strategy,
                                         DetectionMode detection = DetectionMode::Timeout) {
  return ObjectSortingModel(
      World(config::load_scenario(std::string(SORTCHECK_EXAMPLES_DIR) + "/" + name + ".toml")),
      *find_strategy(strategy),
      {.semantics = Semantics::Sync, .readings = {.detection = detection}});
}

/// One sync time unit, every tie resolved the first way.
[[nodiscard]] WorldState tick(const ObjectSortingModel& m, const WorldState& s) {
  std::vector<std::pair<Action, WorldState>> next;
  m.successors(s, next);
  EXPECT_FALSE(next.empty());
  return next.empty() ? s : next.front().second;
}

/// Ticks until `done(s)`, at most `limit` times; returns the number of ticks taken.
template <class Done>
int tick_until(const ObjectSortingModel& m, WorldState& s, Done done, int limit = 200) {
  for (int t = 0; t < limit; ++t) {
    if (done(s)) return t;
    s = tick(m, s);
  }
  ADD_FAILURE() << "condition not reached in " << limit << " ticks";
  return limit;
}

[[nodiscard]] int sent(const WorldState& s, MessageKind k) {
  return static_cast<int>(std::count_if(s.in_flight.begin(), s.in_flight.end(),
                                        [&](const Envelope& e) { return e.kind == k; }));
}

[[nodiscard]] bool all_finished(const WorldState& s) {
  return std::all_of(s.agents.begin(), s.agents.end(),
                     [](const AgentState& a) { return a.phase == Phase::Finish; });
}

// ---- detection (Lin & Hsu §4.1) --------------------------------------------------------

TEST(Detection, TimeoutDeclaresDeadlockAfterTwiceNMinusOneMtt) {
  const auto m = example("paper-section4", "detection");
  WorldState s = initial(m);
  const int found =
      tick_until(m, s, [](const WorldState& w) { return is_waiting(w.agents[0].phase); });
  const int limit = 2 * (4 - 1) * m.world().mtt();  // Theorem 1: 2(N-1)MTT = 24.
  for (int t = 1; t < limit; ++t) {
    s = tick(m, s);
    ASSERT_EQ(sent(s, MessageKind::Blocked), 0) << "at t=" << found + t;
  }
  s = tick(m, s);
  EXPECT_EQ(s.agents[0].scheme.waited, limit);
  EXPECT_EQ(messages(s, MessageKind::Blocked, 0, 1), 1);  // r1 broadcasts blocked(o1).
}

TEST(Detection, LowerPriorityAgentsLeaveToHelpTheFinderOfTheHighest) {
  const auto m = example("paper-section4", "detection");
  WorldState s = initial(m);
  tick_until(m, s, [](const WorldState& w) {
    return sent(w, MessageKind::WillHelp) > 0 && w.agents[1].own != no_object;
  });
  // o1 is nearer x than o2 at equal distance to destination: it has the higher priority.
  EXPECT_TRUE(is_waiting(s.agents[0].phase));
  EXPECT_TRUE(is_waiting(s.agents[2].phase));
  EXPECT_EQ(s.agents[1].phase, Phase::RReply);  // r2 leaves its o2 ...
  EXPECT_EQ(s.agents[1].own, 1);                // ... and remembers it.
  EXPECT_EQ(messages(s, MessageKind::WillHelp, 1, 0), 1);
  EXPECT_EQ(messages(s, MessageKind::WillHelp, 3, 0), 1);  // r4 too.
  // r4 left r2's group: r2 no longer counts it, and r4 queues o2's help again.
  EXPECT_EQ(s.agents[1].partners, 0);
  EXPECT_TRUE(std::binary_search(s.held.begin(), s.held.end(), HeldHelp{3, 1}));
  tick_until(m, s, all_finished);
}

TEST(Detection, ProbeBroadcastsIsBlockedEveryTwoMttAndDetectsWhenUnanswered) {
  const auto m = example("paper-section4", "detection", DetectionMode::Probe);
  WorldState s = initial(m);
  tick_until(m, s, [](const WorldState& w) { return is_waiting(w.agents[0].phase); });
  const int period = 2 * m.world().mtt();
  for (int t = 1; t < period; ++t) s = tick(m, s);
  ASSERT_EQ(sent(s, MessageKind::IsBlocked), 0);
  s = tick(m, s);
  EXPECT_EQ(messages(s, MessageKind::IsBlocked, 0, 1), 1);
  for (int t = 1; t < period; ++t) {
    s = tick(m, s);
    ASSERT_EQ(sent(s, MessageKind::NotBlocked), 0);  // Everyone waits: nobody answers.
    ASSERT_EQ(sent(s, MessageKind::Blocked), 0);
  }
  s = tick(m, s);
  EXPECT_EQ(messages(s, MessageKind::Blocked, 0, 1), 1);
}

TEST(Detection, NotBlockedKeepsTheProberWaiting) {
  // Async, so that r2 stays busy sweeping while r1 waits at o1 (n=2) and probes.
  const ObjectSortingModel m(
      World(config::parse_scenario(three_columns, "test.toml")), *find_strategy("detection"),
      {.semantics = Semantics::Async, .readings = {.detection = DetectionMode::Probe}});
  WorldState s = initial(m);
  s = take(m, s, step(0));
  s = take(m, s, step(0));  // r1 finds o1 and waits.
  const int period = 2 * m.world().mtt();
  for (int t = 0; t < period; ++t) s = take(m, s, step(0));
  EXPECT_EQ(messages(s, MessageKind::IsBlocked, 0, 1), 1);
  s = take(m, s, deliver(0, 1));  // help(o1)
  s = take(m, s, deliver(0, 1));  // is-blocked: r2 is not waiting ...
  EXPECT_EQ(messages(s, MessageKind::NotBlocked, 1, 0), 1);
  s = take(m, s, deliver(1, 0));  // ... and says so.
  for (int t = 0; t < period; ++t) s = take(m, s, step(0));
  EXPECT_EQ(messages(s, MessageKind::Blocked, 0, 1), 0);    // Answered: no deadlock,
  EXPECT_EQ(messages(s, MessageKind::IsBlocked, 0, 2), 2);  // probe again.
  for (int t = 0; t < period; ++t) s = take(m, s, step(0));
  // Unanswered, because the answer is still in flight: r1 declares a deadlock that is not
  // one (r2 is sweeping). Under async a late not-blocked looks like none.
  EXPECT_EQ(messages(s, MessageKind::Blocked, 0, 2), 1);
  EXPECT_EQ(s.agents[1].phase, Phase::Searching);
}

// ---- waiting schemes: detection is its set's own rules -----------------------------------

TEST(WaitingScheme, OnlyDetectionHasOneAndItDeclaresItsReadings) {
  EXPECT_EQ(find_strategy("detection")->scheme, &detection_scheme);
  EXPECT_TRUE(find_strategy("detection")->declares("detection"));
  EXPECT_TRUE(find_strategy("detection")->declares("timer"));
  for (const char* name : {"base", "priority", "feasible"}) {
    EXPECT_EQ(find_strategy(name)->scheme, nullptr) << name;
    EXPECT_FALSE(find_strategy(name)->declares("detection")) << name;
  }
}

/// A scheme of a test's own: it counts its waiting steps and sends nothing.
bool counting_wait(SchemeContext& engine, AgentId a) {
  ++engine.agent(a).scheme.waited;
  return true;
}
constexpr WaitingScheme counting{.may_wait = [](const SchemeState&) { return true; },
                                 .on_waiting = counting_wait,
                                 .on_message = [](SchemeContext&, const Envelope&) {},
                                 .on_stop_waiting = [](SchemeState& me) { me = {}; }};

TEST(WaitingScheme, TheEngineRunsASetsSchemeThroughItsHooksAlone) {
  // `base` with a scheme that only counts: the same run as `base` but for the count, which
  // grows by one a waiting unit and is cleared when the agent stops waiting.
  StrategyTable counted = *find_strategy("base");
  counted.scheme = &counting;
  const auto file = std::string(SORTCHECK_EXAMPLES_DIR) + "/infeasible-4-4.toml";
  const ModelOptions sync{.semantics = Semantics::Sync};
  const ObjectSortingModel plain(World(config::load_scenario(file)), *find_strategy("base"), sync);
  const ObjectSortingModel with(World(config::load_scenario(file)), counted, sync);
  WorldState a = initial(plain), b = initial(with);
  bool counted_once = false;
  for (int t = 0; t < 60; ++t) {
    for (std::size_t i = 0; i < b.agents.size(); ++i) {
      if (!is_waiting(b.agents[i].phase)) {
        EXPECT_EQ(b.agents[i].scheme.waited, 0u);
      }
      counted_once = counted_once || b.agents[i].scheme.waited > 1;
      AgentState without = b.agents[i];
      without.scheme = {};
      ASSERT_EQ(without, a.agents[i]) << "agent " << i << " at t=" << t;
    }
    a = tick(plain, a);
    b = tick(with, b);
  }
  EXPECT_TRUE(counted_once);
}

// ---- priority (Lin & Hsu §4.2) ---------------------------------------------------------

TEST(Priority, WaitingFinderOfALowerObjectOffersHelpToTheHighest) {
  const auto m = example("paper-section4", "priority");
  WorldState s = initial(m);
  tick_until(m, s, [](const WorldState& w) { return w.agents[1].own != no_object; });
  EXPECT_EQ(s.agents[1].phase, Phase::RReply);
  EXPECT_EQ(s.agents[1].object, 0);  // It offers for o1 ...
  const auto offer = std::find_if(s.in_flight.begin(), s.in_flight.end(), [](const Envelope& e) {
    return e.kind == MessageKind::WillHelp && e.from == 1;
  });
  ASSERT_NE(offer, s.in_flight.end());
  EXPECT_TRUE(offer->waiting);  // ... saying it comes from WAITING.
  tick_until(m, s, all_finished);
}

TEST(Priority, SelectHelpTakesTheHighestPriorityAndWaitersLeaveOnlyForAHigherOne) {
  const HelpRequest low{.requester = 1, .object = 1, .distance = 0, .priority = {3, 0, 0}};
  const HelpRequest high{.requester = 2, .object = 2, .distance = 5, .priority = {1, 4, 0}};
  const HelpRequest requests[] = {low, high};
  const LocalView searching{.self = 0, .phase = Phase::Searching};
  EXPECT_EQ(Priority::select_help(searching, requests).allowed, std::vector<std::uint16_t>{1});
  LocalView waiting{.self = 0, .phase = Phase::Waiting, .object = 0, .finder = true};
  waiting.object_priority = {2, 0, 0};  // Between the two.
  EXPECT_EQ(Priority::select_help(waiting, requests).allowed, std::vector<std::uint16_t>{1});
  waiting.object_priority = {0, 9, 9};  // Its own object is the highest it knows.
  EXPECT_TRUE(Priority::select_help(waiting, requests).allowed.empty());
}

TEST(Priority, SelectPartnerPrefersAgentsNotWaitingThenTheNearest) {
  const Offer near_waiting{.helper = 1, .distance = 0, .waiting = true};
  const Offer far_free{.helper = 2, .distance = 3};
  const Offer nearer_free{.helper = 3, .distance = 2};
  const Offer offers[] = {near_waiting, far_free, nearer_free};
  const LocalView me{};
  using Sets = std::vector<std::vector<std::uint16_t>>;
  EXPECT_EQ(Priority::select_partners(me, offers, 1).allowed, (Sets{{2}}));
  EXPECT_EQ(Priority::select_partners(me, offers, 2).allowed, (Sets{{1, 2}}));
  EXPECT_EQ(Base::select_partners(me, offers, 1).allowed, (Sets{{0}}));
}

TEST(ObjectPriority, NearerDestinationThenLowerXThenLowerY) {
  EXPECT_LT(object_priority({5, 5}, {5, 6}), object_priority({0, 0}, {0, 2}));
  EXPECT_LT(object_priority({1, 0}, {0, 1}), object_priority({3, 0}, {2, 1}));
  EXPECT_LT(object_priority({1, 0}, {1, 2}), object_priority({1, 1}, {1, 3}));
}

// ---- feasible (Lin & Hsu §4.3) ---------------------------------------------------------

TEST(Feasible, FinderOfAnUnsatisfiedObjectLeavesToHelpAndComesBack) {
  // Lin & Hsu §4.3's example: n1 = n2 = 4, no feasible sequence; r2 must help r1.
  const auto m = example("infeasible-4-4", "feasible");
  WorldState s = initial(m);
  tick_until(m, s, [](const WorldState& w) { return w.agents[1].own != no_object; });
  EXPECT_EQ(s.agents[1].own, 1);
  EXPECT_EQ(s.agents[1].object, 0);
  EXPECT_TRUE(is_waiting(s.agents[0].phase));  // r1, o1 = s_1, stays.
  tick_until(m, s,
             [](const WorldState& w) { return w.objects[0].status == ObjectStatus::Delivered; });
  tick_until(m, s, [](const WorldState& w) {
    return w.agents[1].own == no_object && is_waiting(w.agents[1].phase);
  });
  EXPECT_EQ(s.agents[1].object, 1);  // Back at o2.
  tick_until(m, s, all_finished);
}

TEST(Feasible, AgentsOfFFollowLoadBalancingWhenASequenceExists) {
  // n = 3, 3 with N = 4: o1, o2 is feasible; load-balancing sends both r3 and r4 to r1.
  const HelpRequest o1{.requester = 0, .object = 0, .agents = 3, .distance = 5};
  const HelpRequest o2{.requester = 1, .object = 1, .agents = 3, .distance = 0};
  const HelpRequest requests[] = {o1, o2};
  for (const AgentId self : {AgentId{2}, AgentId{3}}) {
    const LocalView me{.self = self, .phase = Phase::Searching, .agents_total = 4};
    EXPECT_EQ(Feasible::select_help(me, requests).allowed, std::vector<std::uint16_t>{0});
  }
  // The finders wait: a feasible sequence exists.
  const LocalView r2{.self = 1,
                     .phase = Phase::Waiting,
                     .object = 1,
                     .agents_total = 4,
                     .finder = true,
                     .object_agents = 3};
  const HelpRequest from_r1[] = {o1};
  EXPECT_TRUE(Feasible::select_help(r2, from_r1).allowed.empty());
}

TEST(Feasible, WithoutASequenceFAndTheUnsatisfiedFinderTakeTheSortedOrder) {
  const HelpRequest o1{.requester = 0, .object = 0, .agents = 4, .distance = 5};
  const HelpRequest o2{.requester = 1, .object = 1, .agents = 4, .distance = 0};
  const HelpRequest both[] = {o2, o1};
  const LocalView r3{.self = 2, .phase = Phase::Searching, .agents_total = 4};
  EXPECT_EQ(Feasible::select_help(r3, both).allowed, std::vector<std::uint16_t>{1});  // r1: s_1.
  const LocalView r2{.self = 1,
                     .phase = Phase::Waiting,
                     .object = 1,
                     .agents_total = 4,
                     .finder = true,
                     .object_agents = 4};
  const HelpRequest from_r1[] = {o1};
  EXPECT_EQ(Feasible::select_help(r2, from_r1).allowed, std::vector<std::uint16_t>{0});
  const LocalView r1{.self = 0,
                     .phase = Phase::Waiting,
                     .object = 0,
                     .agents_total = 4,
                     .finder = true,
                     .object_agents = 4};
  const HelpRequest from_r2[] = {o2};
  EXPECT_TRUE(Feasible::select_help(r1, from_r2).allowed.empty());  // o1 = s_1 is satisfiable.
}

}  // namespace
}  // namespace sortcheck::testing

namespace sortcheck::testing {
namespace {

TEST(Detection, ATimeoutBeyondSixteenBitsIsReachedNotWrapped) {
  // Two agents halving a 40000 x 1 line find their objects (n = 2) at once: a deadlock that
  // detection declares after 2(N-1)MTT = 79,998 units of waiting. A 16-bit count wrapped
  // at 65,535 and made the wait a cycle (a wrong `termination` verdict).
  constexpr const char* line = R"(
name = "long-line"
[area]
width = 40000
height = 1
[[agent]]
subarea = [0, 0, 19999, 0]
[[agent]]
subarea = [20000, 0, 39999, 0]
[[object]]
at = [1, 0]
to = [0, 0]
agents = 2
[[object]]
at = [20001, 0]
to = [0, 0]
agents = 2
)";
  const ObjectSortingModel m(World(config::parse_scenario(line, "long-line")),
                             *find_strategy("detection"), {.semantics = Semantics::Sync});
  ASSERT_EQ(m.world().deadlock_timeout(), 79'998u);
  std::vector<WorldState> init;
  m.init_states(init);
  WorldState s = init.front();
  std::uint32_t last = 0;
  bool monotone = true;
  const int ticks = tick_until(
      m, s,
      [&](const WorldState& x) {
        monotone = monotone && x.agents[0].scheme.waited >= last;
        last = x.agents[0].scheme.waited;
        return (x.agents[0].scheme.detect & kDetected) != 0;
      },
      100'000);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(ticks, 80'000);  // A sweep step, the find, then 79,998 units of waiting.
  EXPECT_EQ(s.agents[0].scheme.waited, 79'998u);
}

}  // namespace
}  // namespace sortcheck::testing
