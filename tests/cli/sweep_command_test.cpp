/// `sortcheck sweep`: a family's matrix, its exit status, the smallest failing scenario
/// written out and reproduced by `check`, and bad family files rejected with their line.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "binary.hpp"

namespace {

using nlohmann::json;
using sortcheck::cli::testing::data_file;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::read_text;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::temp_dir;
using sortcheck::cli::testing::write_text;

[[nodiscard]] json cell(const json& matrix, const std::string& strategy,
                        const std::string& property) {
  for (const auto& c : matrix["cells"])
    if (c["strategy"] == strategy && c["property"] == property) return c;
  ADD_FAILURE() << "no cell " << strategy << " " << property;
  return {};
}

TEST(SweepCommand, MatrixCountsEveryScenarioAndWritesTheSmallestFailingOne) {
  const auto out = temp_dir() / "sweep-columns";
  const auto r =
      run({"sweep", data_file("columns-family.toml"), "--out", out.string(), "--json", "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;  // base deadlocks on two large objects found together.
  const json m = json::parse(r.out);
  // 3 free cells: 3 placements of one object x 2 values of n, 3 of two objects x 4.
  EXPECT_EQ(m["scenarios"], 18);
  EXPECT_EQ(m["cells"].size(), 4u);
  const json base = cell(m, "base", "deadlock");
  EXPECT_EQ(base["result"], "violated");
  EXPECT_EQ(base["scenarios"], 18);
  EXPECT_EQ(cell(m, "priority", "deadlock")["result"], "holds");
  // The written scenario reproduces the failure with `check`.
  const std::string file = base["smallest_failing"];
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const auto again =
      run({"check", file, "--strategy", "base", "--property", "deadlock", "--quiet"});
  EXPECT_EQ(again.exit, 1) << again.err;
}

TEST(SweepCommand, TheFourByTwoFamilyGivesThePinnedMatrix) {
#if defined(__SANITIZE_ADDRESS__)
  // 82,432 checks: 3 s in Release, over 10 min under the sanitizers, where the small family
  // above already runs the same code.
  GTEST_SKIP() << "Release only: the whole 4x2 family";
#endif
  const auto r = run({"sweep", example("families/quadrants-4x2.toml"), "--out",
                      (temp_dir() / "sweep-q").string(), "--json", "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["scenarios"], 2576);
  // docs/findings.md "Scenario family": failing scenarios per cell.
  EXPECT_EQ(cell(m, "base", "deadlock")["failing"], 426);
  EXPECT_EQ(cell(m, "detection", "stuck")["failing"], 0);
  EXPECT_EQ(cell(m, "detection", "termination")["failing"], 0);
  EXPECT_EQ(cell(m, "priority", "termination")["failing"], 0);
  EXPECT_EQ(cell(m, "feasible", "termination")["failing"], 0);
  EXPECT_EQ(cell(m, "feasible", "theorem2")["failing"], 0);
  EXPECT_EQ(cell(m, "priority", "deadlock")["failing"], 6);
  EXPECT_EQ(cell(m, "feasible", "deadlock")["failing"], 12);
  EXPECT_EQ(cell(m, "base", "lemma1")["failing"], 152);
  for (const char* s : {"base", "detection", "priority", "feasible"}) {
    EXPECT_EQ(cell(m, s, "safety")["result"], "holds") << s;
    EXPECT_EQ(cell(m, s, "fact1")["result"], "holds") << s;
  }
}

struct BadFamily {
  std::string name, text;
  int line;
};

void PrintTo(const BadFamily& b, std::ostream* os) { *os << b.name; }

class SweepBadFamily : public ::testing::TestWithParam<BadFamily> {};

TEST_P(SweepBadFamily, ExitsTwoNamingFileAndLine) {
  const auto file = temp_dir() / (GetParam().name + ".toml");
  write_text(file, GetParam().text);
  const auto r = run({"sweep", file.string(), "--quiet"});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find(fmt::format("{}:{}: ", file.string(), GetParam().line)), std::string::npos)
      << r.err;
}

/// The layout of columns-family.toml: 2 agents, a 2x2 area, 10 lines before its [family].
[[nodiscard]] std::string layout() {
  const std::string text = read_text(data_file("columns-family.toml"));
  return text.substr(0, text.find("[family]"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, SweepBadFamily,
    ::testing::Values(
        BadFamily{"NoFamilyTable", layout(), 1},
        BadFamily{
            "UnknownKey",
            layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\nto = [1, 0]\ncolour = 1\n",
            18},
        BadFamily{"MoreAgentsNeededThanThereAre",
                  layout() + "[family]\nobjects = [1]\nagents_needed = [1, 3]\nto = [1, 0]\n", 16},
        BadFamily{"UnknownStrategy",
                  layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\n"
                             "to = [1, 0]\nstrategies = [\"nearest\"]\n",
                  18},
        BadFamily{"ObjectsInTheScenarioPart", layout() + "[[object]]\nat = [0, 0]\nto = [1, 0]\n",
                  14}),
    [](const auto& p) { return p.param.name; });

}  // namespace

namespace {

TEST(SweepCommand, AReadingsAxisSaysUnderWhichReadingsEachClaimHolds) {
  const auto family = temp_dir() / "readings-axis.toml";
  // The 4x2 family's layout, two objects needing 3 agents each, under two readings.
  std::string text = read_text(example("families/quadrants-4x2.toml"));
  text = text.substr(0, text.find("[family]")) + R"([family]
objects = [2]
agents_needed = [3, 3]
to = [0, 1]
strategies = ["priority"]
properties = ["stuck"]
variants = ["defaults", "priority-leave=finder-only"]
)";
  write_text(family, text);

  const auto out_dir = temp_dir() / "sweep-readings";
  const auto r = run({"sweep", family.string(), "--out", out_dir.string(), "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.out.find("- priority stuck: holds under defaults; violated under "
                       "priority-leave=finder-only\n"),
            std::string::npos)
      << r.out;
  // The smallest failing scenario keeps its reading: checked again, it fails the same way.
  const auto file = out_dir / "quadrants-4x2.priority.stuck.r2.toml";
  ASSERT_TRUE(std::filesystem::exists(file)) << r.out;
  const auto again = run({"check", file.string(), "--strategy", "priority", "--quiet"});
  EXPECT_EQ(again.exit, 1) << again.out;
  const auto json_run = run({"sweep", family.string(), "--out", out_dir.string(), "--quiet", "--json"});
  const json m = json::parse(json_run.out);
  EXPECT_EQ(m["cells"][1]["reading"], "priority-leave=finder-only");
  EXPECT_EQ(m["cells"][0]["failing"], 0);
  EXPECT_GT(m["cells"][1]["failing"], 0);
}

}  // namespace
