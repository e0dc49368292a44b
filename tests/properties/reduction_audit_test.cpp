/// Partial-order reduction audited against the unreduced search (docs/reduction.md "Audit"):
/// on generated small scenarios, for every strategy set and property group, wherever the
/// unreduced search completes within the budget, the verdicts agree and a reduced
/// counterexample replays and violates its property. Plus the trap the design note warns
/// of, and what the reduction gains on the paper's own example.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "config/scenario_file.hpp"
#include "model/object_sorting_model.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace {

using namespace sortcheck;
using model::ObjectSortingModel;

struct Placed {
  int x, y, n;
};

/// Three agents, one column each of a 3x2 area, and the given objects (all to (1,0), or to
/// (0,0) for one placed at (1,0)).
std::string three_columns(const std::vector<Placed>& objects) {
  std::string toml =
      "name = \"gen\"\n[area]\nwidth = 3\nheight = 2\n"
      "[[agent]]\nsubarea = [0, 0, 0, 1]\n[[agent]]\nsubarea = [1, 0, 1, 1]\n"
      "[[agent]]\nsubarea = [2, 0, 2, 1]\n";
  for (const Placed& o : objects) {
    const bool at_target = o.x == 1 && o.y == 0;
    toml += "[[object]]\nat = [" + std::to_string(o.x) + ", " + std::to_string(o.y) + "]\nto = [" +
            (at_target ? "0, 0" : "1, 0") + "]\nagents = " + std::to_string(o.n) + "\n";
  }
  return toml;
}

std::vector<std::string> generated_scenarios() {
  const std::vector<std::vector<Placed>> sets = {
      {{0, 1, 2}},
      {{2, 1, 3}},
      {{0, 1, 1}, {2, 1, 1}},
      {{0, 1, 2}, {2, 1, 1}},
      {{0, 1, 2}, {2, 1, 2}},
      {{0, 1, 2}, {2, 1, 3}},
      {{0, 1, 3}, {2, 1, 3}},
      {{1, 0, 2}, {0, 1, 2}},
      {{1, 1, 2}, {2, 0, 2}},
      // Two large objects of one finder (issue 20: the reduction once asked select-help of
      // a queue holding both, and feasible threw).
      {{2, 0, 2}, {2, 1, 2}},
      {{0, 0, 2}, {0, 1, 3}, {2, 1, 2}},
  };
  std::vector<std::string> out;
  for (const auto& s : sets) out.push_back(three_columns(s));
  // And the four-agent examples whose unreduced space fits the budget.
  for (const char* name : {"small-objects.toml", "single-large.toml"})
    out.push_back(config::scenario_toml(
        config::load_scenario(std::string(SORTCHECK_EXAMPLES_DIR) + "/" + name), name));
  const std::string finder = std::string(SORTCHECK_TESTS_DATA_DIR) + "/two-objects-one-finder.toml";
  out.push_back(config::scenario_toml(config::load_scenario(finder), finder));
  return out;
}

#ifdef NDEBUG
constexpr std::uint64_t budget = 12'000;  // States per unreduced search.
constexpr int min_compared = 60, min_violations = 20;
constexpr checker::SearchOrder search_orders[] = {checker::SearchOrder::Bfs,
                                                  checker::SearchOrder::Dfs};
#else
constexpr std::uint64_t budget = 5'000;  // Sanitizer builds run about ten times slower.
constexpr int min_compared = 30, min_violations = 8;
constexpr checker::SearchOrder search_orders[] = {checker::SearchOrder::Bfs};
#endif

TEST(ReductionAudit, VerdictsAgreeWithTheUnreducedSearchOnSmallScenarios) {
  int compared = 0, reduced_violations = 0;
  for (const std::string& toml : generated_scenarios()) {
    for (const std::string_view strategy : {"base", "priority", "detection", "feasible"}) {
      const ObjectSortingModel m(model::World(config::parse_scenario(toml, "gen.toml")),
                                 *model::find_strategy(strategy),
                                 {.semantics = model::Semantics::Async});
      for (const char* group : {"safety", "deadlock", "stuck", "termination"}) {
        const auto sel = properties::select(group);
        const std::span<const properties::Property> props(sel.properties);
        for (const auto order : search_orders) {
          const checker::CheckOptions options{.order = order, .max_states = budget};
          const auto full = checker::explore(m, props, options);
          SCOPED_TRACE(toml + std::string(strategy) + " " + group);
          ASSERT_FALSE(checker::ended_on_exception(full)) << full.detail;
          if (full.verdict == checker::Verdict::Incomplete) continue;
          auto reduced_options = options;
          reduced_options.reduce = checker::Reduction::Por;
          const auto reduced = checker::explore(m, props, reduced_options);
          ASSERT_FALSE(checker::ended_on_exception(reduced)) << reduced.detail;
          // A reduced DFS may wander further before its violation than the budget allows.
          if (reduced.verdict == checker::Verdict::Incomplete &&
              full.verdict == checker::Verdict::Violated && order == checker::SearchOrder::Dfs)
            continue;
          ASSERT_TRUE(reduced.stats.reduced);
          ASSERT_EQ(reduced.verdict, full.verdict) << full.property << " / " << reduced.property;
          EXPECT_LE(reduced.stats.states, full.stats.states);
          ++compared;
          if (reduced.verdict != checker::Verdict::Violated) continue;
          ++reduced_violations;
          std::string why;
          const auto path = checker::replay_indices(m, reduced.path, &why);
          ASSERT_TRUE(path.has_value()) << why;
          const auto* p = properties::find(reduced.property);
          ASSERT_NE(p, nullptr);
          if (p->expectation == checker::Expectation::Always) {
            EXPECT_FALSE(p->holds(m, path->states.back())) << reduced.property;
          }
        }
      }
    }
  }
  // The budget must leave enough cases to mean something, violations among them.
  std::printf("reduction audit: %d verdicts compared, %d of them violations\n", compared,
              reduced_violations);
  EXPECT_GE(compared, min_compared);
  EXPECT_GE(reduced_violations, min_violations);
}

/// Builds the model of `toml` under async with `strategy`.
ObjectSortingModel async_model(const std::string& toml, std::string_view strategy = "base") {
  return ObjectSortingModel(model::World(config::parse_scenario(toml, "gen.toml")),
                            *model::find_strategy(strategy),
                            {.semantics = model::Semantics::Async});
}

TEST(ReductionAudit, NoAgentAloneWhileAHelpMayStillArrive) {
  // The trap (docs/reduction.md): at the start every agent searches, and any of them may
  // receive a help from an agent still to find a large object; a help that arrives first
  // is answered first, so no agent's step alone is a stubborn set.
  const auto m = async_model(three_columns({{0, 1, 2}, {2, 1, 2}}));
  std::vector<model::WorldState> init;
  m.init_states(init);
  std::vector<model::Action> reduced;
  m.reduced_actions(init[0], model::reduction_safe_reads, reduced);
  EXPECT_TRUE(reduced.empty());
  // With small objects only, no help is ever sent: one agent's step suffices.
  const auto small = async_model(three_columns({{0, 1, 1}, {2, 1, 1}}));
  init.clear();
  small.init_states(init);
  small.reduced_actions(init[0], model::reduction_safe_reads, reduced);
  ASSERT_EQ(reduced.size(), 1u);
  EXPECT_EQ(reduced[0].kind, model::ActionKind::Step);
}

TEST(ReductionAudit, TimedClaimsAndSyncAreNotReduced) {
  const auto m = async_model(three_columns({{0, 1, 2}}));
  EXPECT_TRUE(m.reduction_applies(model::reduction_safe_reads));
  EXPECT_FALSE(m.reduction_applies(model::kReadsEverything));
  const ObjectSortingModel sync(
      model::World(config::parse_scenario(three_columns({{0, 1, 2}}), "g")),
      *model::find_strategy("base"), {});
  EXPECT_FALSE(sync.reduction_applies(model::reduction_safe_reads));
}

TEST(ReductionAudit, PinnedReducedCountsOfThePaperExample) {
  // The §4 deadlock under async, reduced: fewer states than the 691,144 unreduced, the same
  // verdict. A change to the reduction's rules shows here.
  const ObjectSortingModel m(model::World(config::load_scenario(
                                 std::string(SORTCHECK_EXAMPLES_DIR) + "/paper-section4.toml")),
                             *model::find_strategy("base"), {.semantics = model::Semantics::Async});
  const auto sel = properties::select("safety,deadlock,stuck");
  const auto r = checker::explore(m, std::span<const properties::Property>(sel.properties),
                                  {.reduce = checker::Reduction::Por});
  EXPECT_EQ(r.verdict, checker::Verdict::Violated);
  EXPECT_EQ(r.property, "deadlock");
  std::printf("paper-section4 async reduced: %llu states, %llu transitions\n",
              static_cast<unsigned long long>(r.stats.states),
              static_cast<unsigned long long>(r.stats.transitions));
  EXPECT_TRUE(r.stats.reduced);
  EXPECT_EQ(r.stats.states, 85'231u);
  EXPECT_EQ(r.stats.transitions, 175'585u);
}

}  // namespace
