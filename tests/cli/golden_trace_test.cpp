/// The §4 deadlock traces under base/sync, compared with the golden files beside the examples.
/// Set SORTCHECK_UPDATE_GOLDEN=1 to rewrite them after a deliberate change.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "checker/path.hpp"
#include "cli/trace.hpp"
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

}  // namespace
}  // namespace sortcheck::testing
