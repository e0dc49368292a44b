/// No input crashes the tool: every one-line mutation of every example either is rejected
/// with a ScenarioError or loads, builds a model and explores without error.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <regex>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "binary.hpp"
#include "checker/explorer.hpp"
#include "config/scenario_file.hpp"
#include "model/object_sorting_model.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace {

using namespace sortcheck;

[[nodiscard]] std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (std::istringstream in(text); std::getline(in, line);) lines.push_back(line);
  return lines;
}

[[nodiscard]] std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// Each line deleted, and each integer outside a comment replaced by -1, 0, a huge value
/// and a string.
[[nodiscard]] std::set<std::string> mutants_of(const std::string& text) {
  static const std::regex integer(R"(\b\d+\b)");
  std::set<std::string> out;
  const auto lines = lines_of(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto edited = lines;
    edited.erase(edited.begin() + static_cast<std::ptrdiff_t>(i));
    out.insert(joined(edited));
    const std::string code = lines[i].substr(0, lines[i].find('#'));
    for (auto m = std::sregex_iterator(code.begin(), code.end(), integer);
         m != std::sregex_iterator(); ++m)
      for (const char* by : {"-1", "0", "99999999999", "\"x\""}) {
        edited = lines;
        edited[i].replace(static_cast<std::size_t>(m->position()),
                          static_cast<std::size_t>(m->length()), by);
        out.insert(joined(edited));
      }
  }
  return out;
}

/// Returns whether `text` loaded; fails the test on any exception but ScenarioError.
bool check_mutant(const std::string& text) {
  SCOPED_TRACE("mutant:\n" + text);
  std::optional<model::Scenario> scenario;
  try {
    scenario = config::parse_scenario(text, "mutant.toml");
  } catch (const config::ScenarioError&) {
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "parse_scenario threw something other than ScenarioError: " << e.what();
    return false;
  }
  static const auto selection = properties::select("safety,deadlock,stuck");
  for (const auto semantics : {model::Semantics::Sync, model::Semantics::Async})
    EXPECT_NO_THROW({
      const model::ObjectSortingModel m(model::World(*scenario), *model::find_strategy("base"),
                                        {.semantics = semantics});
      (void)checker::explore(m, std::span<const properties::Property>(selection.properties),
                             {.max_states = 2000});
    });
  return true;
}

TEST(ScenarioMutation, NoMutationOfAnExampleCrashesTheLoaderOrTheChecker) {
  std::size_t loaded = 0, rejected = 0;
  for (const auto& file : cli::testing::example_files())
    for (const auto& text : mutants_of(cli::testing::read_text(file)))
      ++(check_mutant(text) ? loaded : rejected);
  EXPECT_GT(loaded, 0u);
  EXPECT_GT(rejected, 0u);
  std::cout << "mutants: " << loaded << " loaded and explored, " << rejected << " rejected\n";
}

}  // namespace
