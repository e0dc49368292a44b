/// The §4 deadlock trace under base/sync, compared with the golden file beside the example.
/// Set SORTCHECK_UPDATE_GOLDEN=1 to rewrite it after a deliberate change.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "checker/path.hpp"
#include "cli/trace.hpp"
#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

TEST(GoldenTrace, PaperSection4DeadlockUnderBaseSync) {
  const auto m = example_model("paper-section4", Semantics::Sync, *model::find_strategy("base"));
  const auto r = check(m, "safety,deadlock,stuck");
  ASSERT_EQ(r.verdict, checker::Verdict::Violated);
  const auto path = checker::replay_indices(m, r.path);
  ASSERT_TRUE(path.has_value());
  const std::string trace =
      cli::readable_trace(m, *path,
                          {.scenario_file = "examples/paper-section4.toml",
                           .property = r.property,
                           .property_cite = std::string(properties::find(r.property)->cite),
                           .search = "bfs"});
  const std::string golden =
      std::string(SORTCHECK_EXAMPLES_DIR) + "/paper-section4.base.sync.trace";
  if (std::getenv("SORTCHECK_UPDATE_GOLDEN") != nullptr) std::ofstream(golden) << trace;
  std::ifstream in(golden);
  ASSERT_TRUE(in) << "missing " << golden;
  std::ostringstream expected;
  expected << in.rdbuf();
  EXPECT_EQ(trace, expected.str());
}

}  // namespace
}  // namespace sortcheck::testing
