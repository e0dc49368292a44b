/// The model beyond single transitions: ties, the codec, the sweep, and the paper's scale.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "checker/explorer.hpp"
#include "model/state_codec.hpp"
#include "properties/catalogue.hpp"
#include "tests/model/model_fixture.hpp"

namespace sortcheck::testing {
namespace {

std::string example(const std::string& name) {
  std::ifstream in(std::string(SORTCHECK_EXAMPLES_DIR) + "/" + name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Sweep, IsBoustrophedon) {
  const auto cells = boustrophedon({1, 0, 3, 2});
  const std::vector<Cell> expected{{1, 0}, {2, 0}, {3, 0}, {3, 1}, {2, 1},
                                   {1, 1}, {1, 2}, {2, 2}, {3, 2}};
  EXPECT_EQ(cells, expected);
}

TEST(Transitions, ReturningAcceptsHelpGoesRReplyAndRejectReturnsIt) {
  const auto m = make_model(three_columns, Semantics::Async);
  WorldState s = initial(m);
  s.agents[1] = {.phase = Phase::Returning, .pos = {0, 0}, .sweep = 1};
  s.held.push_back({1, 0});
  s.agents[0] = {.phase = Phase::Waiting, .pos = {0, 1}, .sweep = 1, .object = 0};
  s.objects[0].status = ObjectStatus::Waiting;
  s = take(m, s, step(1));
  EXPECT_EQ(s.agents[1].phase, Phase::RReply);
  s.agents[0].partners = 1;  // Someone else was accepted first: r2 is not needed.
  s = take(m, s, deliver(1, 0));
  s = take(m, s, deliver(0, 1));
  EXPECT_EQ(s.agents[1].phase, Phase::Returning);
}

TEST(Transitions, IReplyAcceptedGoesIHelpingThenIncompleteGroupIWaiting) {
  const auto m = make_model(example("paper-section4.toml"), Semantics::Async);
  WorldState s = initial(m);
  s.agents[0] = {.phase = Phase::Waiting, .pos = {1, 0}, .sweep = 1, .object = 0};
  s.objects[0].status = ObjectStatus::Waiting;
  s.agents[2] = {.phase = Phase::IReply, .pos = {1, 1}, .sweep = 1, .object = 0};
  s.in_flight.push_back(
      {.to = 0, .from = 2, .kind = MessageKind::WillHelp, .object = 0, .pos = {1, 1}});
  s = take(m, s, deliver(2, 0));
  s = take(m, s, deliver(0, 2));
  EXPECT_EQ(s.agents[2].phase, Phase::IHelping);
  s = take(m, s, step(2));
  EXPECT_EQ(s.agents[2].phase, Phase::IWaiting);  // 2 of 3: incomplete.
  EXPECT_EQ(s.agents[2].pos, (Cell{1, 0}));
}

TEST(Transitions, IMovingDeliversThenIReturning) {
  const auto m = make_model(three_columns, Semantics::Async);
  WorldState s = initial(m);
  s.agents[0] = {.phase = Phase::Moving, .pos = {1, 0}, .sweep = 1, .object = 0};
  s.agents[2] = {.phase = Phase::IMoving, .pos = {1, 0}, .sweep = 1, .object = 0};
  s.objects[0] = {.status = ObjectStatus::Carried, .pos = {1, 0}};
  s = take(m, s, carry(0));
  EXPECT_EQ(s.objects[0].status, ObjectStatus::Delivered);
  EXPECT_EQ(s.agents[0].phase, Phase::Returning);
  EXPECT_EQ(s.agents[2].phase, Phase::IReturning);
}

TEST(Ties, EquidistantRequestersAreBothExplored) {
  // r2 in the middle column hears help from r1 and r3, each object 1 cell away.
  const std::string toml = R"(
[area]
width = 3
height = 1
[[agent]]
subarea = [0, 0, 0, 0]
[[agent]]
subarea = [1, 0, 1, 0]
[[agent]]
subarea = [2, 0, 2, 0]
[[object]]
at = [0, 0]
to = [1, 0]
agents = 2
[[object]]
at = [2, 0]
to = [1, 0]
agents = 2
)";
  const auto m = make_model(toml, Semantics::Sync);
  WorldState s = initial(m);
  s = m.next_state(s, {.kind = ActionKind::Tick});  // r1, r3 find; r2 finishes its sweep.
  s = m.next_state(s, {.kind = ActionKind::Tick});  // help delivered, busy sent
  std::vector<Action> acts;
  m.actions(s, acts);
  ASSERT_EQ(acts.size(), 2u);  // IDLE r2: will-help to r1 or to r3.
  std::vector<WorldState> next{m.next_state(s, acts[0]), m.next_state(s, acts[1])};
  EXPECT_NE(next[0], next[1]);
}

TEST(NearestSets, TiesAtTheCutOffGiveEveryCombination) {
  const std::vector<Offer> offers{{0, {}, 1}, {1, {}, 2}, {2, {}, 2}, {3, {}, 2}, {4, {}, 5}};
  const auto sets = nearest_sets(offers, 2);
  const std::vector<std::vector<std::uint16_t>> expected{{0, 1}, {0, 2}, {0, 3}};
  EXPECT_EQ(sets, expected);
  EXPECT_EQ(nearest_sets(offers, 5).size(), 1u);
  EXPECT_EQ(nearest_sets(offers, 0), (std::vector<std::vector<std::uint16_t>>{{}}));
}

/// Every reachable state decodes to itself, under both semantics, with and without the
/// timed claims' monitors (under async they keep Fact 1's happens-before sets).
TEST(StateCodec, RoundTripsEveryReachableState) {
  struct Case {
    const char* file;
    Semantics semantics;
    bool monitors;
  };
  for (const Case& c : {Case{"small-objects.toml", Semantics::Sync, false},
                        {"small-objects.toml", Semantics::Async, false},
                        {"single-large.toml", Semantics::Sync, true},
                        {"single-large.toml", Semantics::Async, true}}) {
    const auto [file, semantics, monitors] = c;
    const auto m = make_model(example(file), semantics, "priority",
                              semantics == Semantics::Sync ? 2 : 1, monitors);
    bool answered = false;       // Some state kept a help answered before a find.
    std::set<std::string> seen;  // Encodings, as strings.
    std::deque<WorldState> todo{initial(m)};
    std::vector<std::pair<Action, WorldState>> succ;
    while (!todo.empty()) {
      const WorldState s = todo.front();
      todo.pop_front();
      std::vector<std::uint8_t> bytes;
      m.encode(s, bytes);
      if (!seen.insert(std::string(bytes.begin(), bytes.end())).second) continue;
      ASSERT_EQ(m.decode(bytes), s);
      answered = answered || s.monitors.answered != 0;
      // The parts tile the same bytes, one per agent and one for the objects.
      std::vector<std::uint8_t> parted;
      std::vector<std::uint32_t> ends(m.part_count());
      m.encode_parts(s, parted, ends);
      ASSERT_EQ(parted, bytes);
      ASSERT_TRUE(std::is_sorted(ends.begin(), ends.end()));
      ASSERT_EQ(ends.back(), bytes.size());
      succ.clear();
      m.successors(s, succ);
      for (auto& [a, t] : succ) todo.push_back(std::move(t));
    }
    EXPECT_GT(seen.size(), 10u);
    EXPECT_EQ(answered, monitors && semantics == Semantics::Async);
  }
}

/// The paper's simulation scale (Lin & Hsu §5: up to 50 agents, 200 objects): the model
/// runs there; exhaustive checking is for small N and M, so the search is bounded.
TEST(Scale, PaperSimulationSizeRunsUnderABound) {
  Scenario sc{.name = "paper-scale", .width = 100, .height = 100};
  for (int a = 0; a < 50; ++a) sc.subareas.push_back({2 * a, 0, 2 * a + 1, 99});
  for (int o = 0; o < 200; ++o)
    sc.objects.push_back({.at = {(o * 37) % 100, (o * 53) % 100 == 0 ? 1 : (o * 53) % 100},
                          .to = {(o * 11) % 100, (o * 7) % 100},
                          .agents = 1 + o % 5});
  std::set<std::pair<int, int>> cells;
  for (auto& o : sc.objects)
    while (!cells.insert({o.at.x, o.at.y}).second) o.at.y = (o.at.y + 1) % 100;
  for (const auto semantics : {Semantics::Sync, Semantics::Async}) {
    const ObjectSortingModel m(World(sc), *find_strategy("base"), {.semantics = semantics});
    const auto sel = properties::select("safety,deadlock,stuck");
    const auto r = checker::explore(m, std::span<const properties::Property>(sel.properties),
                                    {.max_states = 2000});
    EXPECT_EQ(r.verdict, checker::Verdict::Incomplete);
    EXPECT_EQ(r.stats.states, 2000u);
  }
}

}  // namespace
}  // namespace sortcheck::testing

// Issue 11, sound counters: every bounded field of a state holds every value a scenario the
// loader accepts can give it (config/scenario_file.hpp's limits).
namespace sortcheck::testing {
namespace {

using config::max_agents;
using config::max_cells;
using config::max_objects;

// Agent and object ids keep a value for "none" above the largest id.
static_assert(max_agents - 1 < no_agent);
static_assert(max_objects - 1 < no_object);
// Partners and blocked messages heard count agents; the sweep index counts cells.
static_assert(max_agents <= std::numeric_limits<decltype(AgentState::partners)>::max());
static_assert(max_agents <= std::numeric_limits<decltype(SchemeState::heard)>::max());
static_assert(max_cells <= std::numeric_limits<decltype(AgentState::sweep)>::max());
// Time units with a large find, and |W_b|, count objects and agents (Monitors).
static_assert(max_objects <= std::numeric_limits<decltype(Monitors::batches)>::max());
static_assert(max_agents <= std::numeric_limits<decltype(Monitors::w_size)::value_type>::max());

TEST(Limits, TheLongestDetectionTimeoutTheLoaderAllowsFitsTheWaitCounters) {
  // 2(N-1)MTT is largest for the most agents on the longest line: 1000 agents, 10^6 cells.
  std::string text = fmt::format("[area]\nwidth = {}\nheight = 1\n", max_cells);
  const long per = max_cells / max_agents;
  for (long a = 0; a < max_agents; ++a)
    text += fmt::format("[[agent]]\nsubarea = [{}, 0, {}, 0]\n", a * per, (a + 1) * per - 1);
  const World world(config::parse_scenario(text, "longest.toml"));
  const std::uint64_t exact = 2 * std::uint64_t{max_agents - 1} * std::uint64_t{max_cells - 1};
  EXPECT_EQ(world.deadlock_timeout(), exact);
  EXPECT_LE(exact, std::numeric_limits<decltype(SchemeState::waited)>::max());
  EXPECT_LE(exact, std::numeric_limits<decltype(Monitors::waited)::value_type>::max());
  EXPECT_LE(exact, std::numeric_limits<decltype(Monitors::w_steady)::value_type>::max());
}

}  // namespace
}  // namespace sortcheck::testing
