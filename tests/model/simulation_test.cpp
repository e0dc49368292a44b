/// Random runs (checker/simulator.hpp, ObjectSortingModel::random_step) and random
/// scenarios (model/generator.hpp): every random step is a legal action, `legal_successor`
/// agrees with the listed actions, runs find what exhaustive search finds on small cases,
/// and the generator keeps its stated distribution.

#include <gtest/gtest.h>

#include <deque>
#include <set>

#include "checker/simulator.hpp"
#include "model/generator.hpp"
#include "model_fixture.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::testing {
namespace {

[[nodiscard]] std::string paper_section4() {
  return std::string(SORTCHECK_EXAMPLES_DIR) + "/paper-section4.toml";
}

[[nodiscard]] ObjectSortingModel section4(Semantics semantics, const std::string& strategy,
                                          int latency = 1) {
  return ObjectSortingModel(World(config::load_scenario(paper_section4())),
                            *find_strategy(strategy), {.semantics = semantics, .latency = latency});
}

[[nodiscard]] checker::RunResult<ObjectSortingModel> run_once(const ObjectSortingModel& m,
                                                              const properties::Selection& sel,
                                                              std::uint64_t seed,
                                                              std::uint64_t max_steps = 100'000) {
  checker::Random rng(seed, 0);
  return checker::random_run(
      m, std::span<const properties::Property>(sel.properties), {.max_steps = max_steps}, rng,
      [&](WorldState& s, checker::Random& g, Action& a) { return m.random_step(s, g, a); },
      [](const WorldState&) {});
}

TEST(LegalSuccessor, AgreesWithTheListedActionsOnEveryReachableState) {
  for (const auto& [semantics, latency] :
       {std::pair{Semantics::Sync, 2}, std::pair{Semantics::Async, 1}}) {
    const auto m = section4(semantics, "base", latency);
    std::deque<WorldState> frontier{initial(m)};
    std::set<std::string> seen;
    std::size_t checked = 0;
    while (!frontier.empty() && checked < 3000) {
      const WorldState s = frontier.front();
      frontier.pop_front();
      std::vector<std::uint8_t> bytes;
      m.encode(s, bytes);
      if (!seen.insert(std::string(bytes.begin(), bytes.end())).second) continue;
      ++checked;
      m.for_each_successor(s, [&](const Action& a, const WorldState& next) {
        const auto legal = m.legal_successor(s, a);
        ASSERT_TRUE(legal.has_value()) << kind_name(a.kind);
        EXPECT_EQ(*legal, next);
        Action longer = a;
        longer.choices.push_back(0);
        EXPECT_FALSE(m.legal_successor(s, longer).has_value()) << "an unasked choice";
        if (!a.choices.empty()) {
          Action shorter = a;
          shorter.choices.pop_back();
          EXPECT_FALSE(m.legal_successor(s, shorter).has_value()) << "a missing choice";
          Action out_of_range = a;
          out_of_range.choices.back() = 0xFFFF;
          EXPECT_FALSE(m.legal_successor(s, out_of_range).has_value());
        }
        frontier.push_back(next);
      });
    }
    EXPECT_GT(checked, 100u);
  }
}

TEST(LegalSuccessor, RefusesAnActionThatIsNotEnabled) {
  const auto m = section4(Semantics::Async, "base");
  const WorldState s = initial(m);
  // Nothing is in flight at the start: no delivery, and no carrying.
  EXPECT_FALSE(m.legal_successor(s, {.kind = ActionKind::Deliver, .agent = 0, .peer = 1}));
  EXPECT_FALSE(m.legal_successor(s, {.kind = ActionKind::Carry, .agent = 0}));
  EXPECT_FALSE(m.legal_successor(s, {.kind = ActionKind::Tick}));
  EXPECT_TRUE(m.legal_successor(s, {.kind = ActionKind::Step, .agent = 0}));
}

TEST(RandomStep, EveryStepIsALegalActionWithTheSameSuccessor) {
  for (const auto& [semantics, strategy] :
       {std::pair{Semantics::Sync, "detection"}, std::pair{Semantics::Async, "base"},
        std::pair{Semantics::Async, "priority"}}) {
    const auto m = section4(semantics, strategy, semantics == Semantics::Sync ? 3 : 1);
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      checker::Random rng(seed);
      WorldState s = initial(m);
      for (int step = 0; step < 400; ++step) {
        const WorldState before = s;
        Action a;
        if (!m.random_step(s, rng, a)) {
          EXPECT_EQ(s, before) << "a failed step changed the state";
          break;
        }
        const auto legal = m.legal_successor(before, a);
        ASSERT_TRUE(legal.has_value()) << "seed " << seed << " step " << step;
        ASSERT_EQ(*legal, s);
      }
    }
  }
}

TEST(RandomRun, FindsTheSectionFourDeadlockAndEndsStuckUnderBase) {
  // Lin & Hsu §4: under base the example deadlocks on every run (sync, latency 1).
  const auto m = section4(Semantics::Sync, "base");
  const auto deadlock = properties::select("deadlock");
  const auto stuck = properties::select("safety,stuck");
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const auto a = run_once(m, deadlock, seed);
    EXPECT_EQ(a.end, checker::RunEnd::Violated);
    EXPECT_EQ(a.property, "deadlock");
    const auto b = run_once(m, stuck, seed);
    EXPECT_EQ(b.end, checker::RunEnd::Violated);
    EXPECT_EQ(b.property, "stuck");
    // The run replays action by action to a state that still violates.
    WorldState s = initial(m);
    for (const auto& action : a.actions) s = *m.legal_successor(s, action);
    EXPECT_FALSE(properties::find("deadlock")->holds(m, s));
  }
}

TEST(RandomRun, FinishesUnderPriorityAndStopsAtTheStepBound) {
  const auto m = section4(Semantics::Async, "priority");
  const auto sel = properties::select("safety,stuck");
  for (std::uint64_t seed = 0; seed < 20; ++seed)
    EXPECT_EQ(run_once(m, sel, seed).end, checker::RunEnd::Finished) << seed;
  const auto cut = run_once(m, sel, 0, 3);
  EXPECT_EQ(cut.end, checker::RunEnd::Cut);
  EXPECT_EQ(cut.actions.size(), 3u);
}

TEST(RandomRun, TheSameSeedGivesTheSameRun) {
  const auto m = section4(Semantics::Async, "detection");
  const auto sel = properties::select("safety,stuck");
  const auto a = run_once(m, sel, 42), b = run_once(m, sel, 42), c = run_once(m, sel, 43);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_NE(a.actions, c.actions);
}

TEST(Random, DrawsAreUniformAndFixedByTheSeed) {
  checker::Random a(7), b(7);
  std::array<int, 6> counts{};
  for (int i = 0; i < 60'000; ++i) {
    const auto v = a.below(6);
    ASSERT_EQ(v, b.below(6));
    ++counts[v];
  }
  for (const int c : counts) EXPECT_NEAR(c, 10'000, 500);
  // The engine is std::mt19937_64, specified to the bit: its 10000th output is fixed.
  std::mt19937_64 engine(5489u);
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
}

TEST(TileArea, EqualRectanglesThatCoverTheArea) {
  for (const auto& [w, h, n] :
       {std::tuple{100, 100, 10}, std::tuple{100, 100, 30}, std::tuple{100, 100, 7},
        std::tuple{10, 7, 6}, std::tuple{4, 2, 4}}) {
    const auto tiles = tile_area(w, h, n);
    ASSERT_EQ(static_cast<int>(tiles.size()), n);
    int cells = 0, smallest = w * h, largest = 0;
    for (const Rect& r : tiles) {
      cells += r.cells();
      smallest = std::min(smallest, r.cells());
      largest = std::max(largest, r.cells());
    }
    EXPECT_EQ(cells, w * h);
    // World rejects overlaps and gaps; sides differ by at most one cell.
    Scenario s{.width = w, .height = h, .subareas = tiles};
    EXPECT_NO_THROW(World{s});
    for (const Rect& r : tiles) {
      EXPECT_LE(std::abs((r.x1 - r.x0) - (tiles[0].x1 - tiles[0].x0)), 1);
      EXPECT_LE(std::abs((r.y1 - r.y0) - (tiles[0].y1 - tiles[0].y0)), 1);
    }
  }
  // 4 agents on 4x2 is the paper's §4 layout: quadrants of two cells.
  EXPECT_EQ(tile_area(4, 2, 4)[1], (Rect{2, 0, 3, 0}));
  EXPECT_EQ(tile_area(100, 100, 7).size(), 7u);  // A prime: strips.
  EXPECT_THROW((void)tile_area(2, 2, 5), std::invalid_argument);
}

TEST(GenerateScenario, DistinctCellsNeedsInRangeAndReproducible) {
  const GenerateSpec spec{
      .width = 20, .height = 10, .agents = 5, .objects = 60, .need_min = 2, .need_max = 4};
  checker::Random a(3, 0), b(3, 0), c(4, 0);
  const Scenario s = generate_scenario(spec, a);
  EXPECT_EQ(s.objects.size(), 60u);
  std::set<Cell> cells;
  std::array<int, 5> needs{};
  for (const auto& o : s.objects) {
    EXPECT_TRUE(cells.insert(o.at).second) << "two objects on one cell";
    EXPECT_NE(o.at, o.to);
    ASSERT_GE(o.agents, 2);
    ASSERT_LE(o.agents, 4);
    ++needs[o.agents];
  }
  EXPECT_GT(needs[2], 0);
  EXPECT_GT(needs[4], 0);
  EXPECT_NO_THROW(World{s});
  const Scenario again = generate_scenario(spec, b);
  EXPECT_EQ(again.objects.size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_EQ(again.objects[i].at, s.objects[i].at);
    EXPECT_EQ(again.objects[i].to, s.objects[i].to);
    EXPECT_EQ(again.objects[i].agents, s.objects[i].agents);
  }
  EXPECT_NE(generate_scenario(spec, c).objects[0].at, s.objects[0].at);
  // A common destination is never an object's initial cell; n_i is capped at N.
  GenerateSpec full{
      .width = 3, .height = 1, .agents = 1, .objects = 2, .need_max = 9, .to = Cell{1, 0}};
  checker::Random d(1);
  const Scenario f = generate_scenario(full, d);
  for (const auto& o : f.objects) {
    EXPECT_NE(o.at, (Cell{1, 0}));
    EXPECT_EQ(o.agents, 1);
  }
  full.objects = 3;
  EXPECT_THROW((void)generate_scenario(full, d), std::invalid_argument);
}

}  // namespace
}  // namespace sortcheck::testing
