/// Every example under every strategy set and both semantics, with pinned verdicts and
/// counts: a change to the model's semantics shows here, and must be deliberate.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

struct Pin {
  const char* example;
  const char* strategy;
  Semantics semantics;
  int latency;
  const char* properties;
  checker::Verdict verdict;
  const char* violated;  ///< The failing property's name, "" if none.
  std::uint64_t states;
  std::uint64_t transitions;
  std::uint32_t depth;
  std::uint64_t max_states = 0;  ///< A bound, for spaces too large for the suite.
};

using checker::Verdict;
constexpr auto Sync = Semantics::Sync;
constexpr auto Async = Semantics::Async;
const char* const defaults = "safety,deadlock,stuck";

// clang-format off
const Pin pins[] = {
#include "tests/properties/pins.inc"
};
// clang-format on

void PrintTo(const Pin& p, std::ostream* os) {
  *os << fmt::format("{} {} {} latency {} {}", p.example, p.strategy,
                     model::semantics_name(p.semantics), p.latency, p.properties);
}

/// The pins whose exploration is complete: there BFS and DFS must agree.
std::vector<Pin> complete_pins() {
  std::vector<Pin> out;
  for (const Pin& p : pins)
    if (p.verdict == Verdict::Holds) out.push_back(p);
  return out;
}

std::string name_of(const ::testing::TestParamInfo<Pin>& info) {
  std::string n = fmt::format("{}_{}_{}{}_{}", info.param.example, info.param.strategy,
                              model::semantics_name(info.param.semantics), info.param.latency,
                              info.param.properties);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n + std::to_string(info.index);
}

class PinnedCounts : public ::testing::TestWithParam<Pin> {};

TEST_P(PinnedCounts, VerdictAndCountsAreAsPinned) {
  const Pin& p = GetParam();
  const auto m =
      example_model(p.example, p.semantics, *model::find_strategy(p.strategy), p.latency);
  const auto r = check(m, p.properties, {.max_states = p.max_states});
  EXPECT_EQ(r.verdict, p.verdict);
  EXPECT_EQ(r.property, p.violated);
  EXPECT_EQ(r.stats.states, p.states);
  EXPECT_EQ(r.stats.transitions, p.transitions);
  EXPECT_EQ(r.stats.depth, p.depth);
}

class CompleteSpaces : public ::testing::TestWithParam<Pin> {};

/// Depth-first search visits exactly the states breadth-first search does.
TEST_P(CompleteSpaces, DfsAgreesWithBfs) {
  const Pin& p = GetParam();
  const auto m =
      example_model(p.example, p.semantics, *model::find_strategy(p.strategy), p.latency);
  const auto r = check(m, p.properties, {.order = checker::SearchOrder::Dfs});
  EXPECT_EQ(r.verdict, Verdict::Holds);
  EXPECT_EQ(r.stats.states, p.states);
  EXPECT_EQ(r.stats.transitions, p.transitions);
}

INSTANTIATE_TEST_SUITE_P(Examples, PinnedCounts, ::testing::ValuesIn(pins), name_of);
INSTANTIATE_TEST_SUITE_P(Examples, CompleteSpaces, ::testing::ValuesIn(complete_pins()), name_of);

}  // namespace
}  // namespace sortcheck::testing
