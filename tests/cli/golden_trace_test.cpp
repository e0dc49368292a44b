/// The §4 deadlock traces under base/sync, compared with the golden files beside the examples.
/// Set SORTCHECK_UPDATE_GOLDEN=1 to rewrite them after a deliberate change.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "checker/path.hpp"
#include "cli/trace.hpp"
#include "model/names.hpp"
#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

/// The readable base/sync counterexample of `example` equals examples/EXAMPLE.base.sync.trace.
void expect_golden_base_sync_trace(const std::string& example) {
  const auto m = example_model(example, Semantics::Sync, *model::find_strategy("base"));
  const auto r = check(m, "safety,deadlock,stuck");
  ASSERT_EQ(r.verdict, checker::Verdict::Violated);
  const auto path = checker::replay_indices(m, r.path);
  ASSERT_TRUE(path.has_value());
  const std::string trace =
      cli::readable_trace(m, cli::record(m, *path),
                          {.scenario_file = "examples/" + example + ".toml",
                           .property = r.property,
                           .property_cite = std::string(properties::find(r.property)->cite),
                           .search = "bfs"});
  const std::string golden =
      std::string(SORTCHECK_EXAMPLES_DIR) + "/" + example + ".base.sync.trace";
  if (std::getenv("SORTCHECK_UPDATE_GOLDEN") != nullptr) std::ofstream(golden) << trace;
  std::ifstream in(golden);
  ASSERT_TRUE(in) << "missing " << golden;
  std::ostringstream expected;
  expected << in.rdbuf();
  EXPECT_EQ(trace, expected.str());
}

TEST(GoldenTrace, PaperSection4DeadlockUnderBaseSync) {
  expect_golden_base_sync_trace("paper-section4");
}

/// Lin & Hsu §4 as told: r3 and r4 help from SEARCHING and all four end in WAITING.
TEST(GoldenTrace, PaperStoryDeadlockUnderBaseSync) { expect_golden_base_sync_trace("paper-story"); }

/// The wait-for edges the pictures draw (cli/world_view.hpp): none before anyone waits; at
/// the §4 deadlock, under both semantics, the finders r1 and r2 wait for each other (each
/// holds the other's help) and for the helper holding it, and each helper for its finder.
TEST(WaitFor, TheSection4DeadlockIsACycleOfFindersEachHoldingTheOthersHelp) {
  for (const auto semantics : {Semantics::Sync, Semantics::Async}) {
    const auto m = example_model("paper-section4", semantics, *model::find_strategy("base"));
    const auto r = check(m, "safety,stuck");
    ASSERT_EQ(r.verdict, checker::Verdict::Violated);
    const auto path = checker::replay_indices(m, r.path);
    ASSERT_TRUE(path.has_value());
    EXPECT_TRUE(cli::wait_for_edges(m, path->states.front()).empty());
    std::set<std::pair<std::string, std::string>> edges;
    for (const auto& e : cli::wait_for_edges(m, path->states.back()))
      edges.insert({model::agent_name(e.waiter), model::agent_name(e.on)});
    const std::set<std::pair<std::string, std::string>> cycle = {
        {"r1", "r2"}, {"r2", "r1"}, {"r1", "r4"}, {"r2", "r3"}, {"r3", "r1"}, {"r4", "r2"}};
    EXPECT_EQ(edges, cycle);
  }
}

}  // namespace
}  // namespace sortcheck::testing
