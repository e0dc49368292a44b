/// Every rejection of cli.md "Scenario files", through `parse_scenario`: a ScenarioError
/// whose message starts with "ORIGIN:LINE:" naming the offending key or table.

#include "config/scenario_file.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace {

using sortcheck::config::parse_scenario;
using sortcheck::config::ScenarioError;

/// A valid 3x1 scenario; the tests edit it by line number.
constexpr std::string_view base = R"(name = "base"
[area]
width = 3
height = 1
[[agent]]
subarea = [0, 0, 0, 0]
[[agent]]
subarea = [1, 0, 2, 0]
[[object]]
at = [0, 0]
to = [2, 0]
agents = 2
)";

/// `base` with each numbered line (from 1) replaced; a replacement may span several lines.
[[nodiscard]] std::string edited(std::initializer_list<std::pair<int, std::string_view>> edits) {
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < base.size();) {
    const std::size_t end = base.find('\n', start);
    lines.emplace_back(base.substr(start, end - start));
    start = end + 1;
  }
  for (const auto& [line, text] : edits) lines.at(static_cast<std::size_t>(line - 1)) = text;
  return fmt::format("{}\n", fmt::join(lines, "\n"));
}

void expect_rejected(const std::string& text, long line, std::string_view fragment) {
  try {
    (void)parse_scenario(text, "s.toml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.starts_with(fmt::format("s.toml:{}: ", line))) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(ScenarioFile, AcceptsTheBaseScenario) {
  const auto s = parse_scenario(std::string(base), "s.toml");
  EXPECT_EQ(s.name, "base");
  EXPECT_EQ(s.width, 3);
  EXPECT_EQ(s.subareas.size(), 2u);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].agents, 2);
}

TEST(ScenarioFile, AcceptsEveryExample) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SORTCHECK_EXAMPLES_DIR))
    if (entry.path().extension() == ".toml") {
      ++files;
      EXPECT_NO_THROW((void)sortcheck::config::load_scenario(entry.path().string())) << entry;
    }
  EXPECT_GE(files, 4u);
}

TEST(ScenarioFile, RejectsAnUnknownTopLevelKeyNamingTheLine) {
  expect_rejected(edited({{1, "name = \"base\"\ncolour = 1"}}), 2, "unknown key 'colour'");
}

TEST(ScenarioFile, RejectsAnUnknownAreaKeyNamingTheLine) {
  expect_rejected(edited({{4, "height = 1\ndepth = 1"}}), 5, "unknown key 'depth' in [area]");
}

TEST(ScenarioFile, RejectsAnUnknownAgentKeyNamingTheLine) {
  expect_rejected(edited({{8, "subarea = [1, 0, 2, 0]\nspeed = 2"}}), 9,
                  "unknown key 'speed' in agent r2");
}

TEST(ScenarioFile, RejectsAnUnknownObjectKeyNamingTheLine) {
  expect_rejected(edited({{12, "agents = 2\nmass = 5"}}), 13, "unknown key 'mass' in object o1");
}

TEST(ScenarioFile, RejectsOverlappingSubareasNamingTheLine) {
  expect_rejected(edited({{8, "subarea = [0, 0, 2, 0]"}}), 8, "overlaps r1's (line 6)");
}

TEST(ScenarioFile, RejectsMissingSubareasNamingTheAreaLine) {
  expect_rejected(edited({{8, "subarea = [1, 0, 1, 0]"}}), 2, "cell (2,0) belongs to no agent");
}

TEST(ScenarioFile, RejectsASubareaOutsideTheAreaNamingTheLine) {
  expect_rejected(edited({{8, "subarea = [1, 0, 3, 0]"}}), 8, "outside the 3x1 area");
}

TEST(ScenarioFile, RejectsAnEmptySubareaNamingTheLine) {
  expect_rejected(edited({{8, "subarea = [2, 0, 1, 0]"}}), 8, "x0 <= x1");
}

TEST(ScenarioFile, RejectsAnObjectOutsideTheAreaNamingTheLine) {
  expect_rejected(edited({{10, "at = [0, 1]"}}), 10, "at = [0, 1] is outside");
}

TEST(ScenarioFile, RejectsADestinationOutsideTheAreaNamingTheLine) {
  expect_rejected(edited({{11, "to = [-1, 0]"}}), 11, "to = [-1, 0] is outside");
}

TEST(ScenarioFile, RejectsTwoObjectsOnOneCellNamingTheLine) {
  expect_rejected(edited({{12, "agents = 2\n[[object]]\nto = [1, 0]\nat = [0, 0]\nagents = 1"}}),
                  15, "cell (0,0) already holds o1");
}

TEST(ScenarioFile, RejectsFewerThanOneAgentPerObjectNamingTheLine) {
  expect_rejected(edited({{12, "agents = 0"}}), 12, "at least 1");
}

TEST(ScenarioFile, RejectsMoreAgentsPerObjectThanTheScenarioHasNamingTheLine) {
  expect_rejected(edited({{12, "agents = 3"}}), 12, "N < n_max");
}

TEST(ScenarioFile, RejectsATomlSyntaxErrorNamingTheLine) {
  expect_rejected(edited({{4, "height = "}}), 4, "");
}

TEST(ScenarioFile, RejectsAStringWhereAnIntegerIsExpectedNamingTheLine) {
  expect_rejected(edited({{3, "width = \"3\""}}), 3, "area.width must be an integer");
}

TEST(ScenarioFile, RejectsAnObjectCountThatIsNotAnIntegerNamingTheLine) {
  expect_rejected(edited({{12, "agents = 2.0"}}), 12, "agents must be an integer");
}

TEST(ScenarioFile, RejectsAnArrayOfTheWrongLengthNamingTheLine) {
  expect_rejected(edited({{6, "subarea = [0, 0, 0]"}}), 6, "array of 4 integers");
}

TEST(ScenarioFile, RejectsAMissingAreaAtLineOne) {
  expect_rejected(edited({{2, ""}, {3, ""}, {4, ""}}), 1, "needs 'area'");
}

TEST(ScenarioFile, RejectsMissingAgentsAtLineOne) {
  expect_rejected(edited({{5, ""}, {6, ""}, {7, ""}, {8, ""}}), 1, "needs 'agent'");
}

TEST(ScenarioFile, RejectsAnAgentTableWithoutASubareaNamingItsLine) {
  expect_rejected(edited({{6, ""}}), 5, "agent r1 needs 'subarea'");
}

TEST(ScenarioFile, RejectsEmptyTextAtLineOne) { expect_rejected("", 1, "needs 'area'"); }

}  // namespace
