/// RunConfig: one validation of a run's settings, whatever gives them (command line, trace
/// header, family file, the C++ API).

#include "config/run_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "config/scenario_file.hpp"
#include "model/strategies/registry.hpp"

namespace sortcheck::config {
namespace {

[[nodiscard]] model::Scenario paper_section4() {
  return load_scenario(std::string(SORTCHECK_EXAMPLES_DIR) + "/paper-section4.toml");
}

/// configure() throws a ConfigError whose message contains `fragment`.
void expect_refused(const RunSettings& s, const std::string& fragment) {
  try {
    (void)configure(paper_section4(), s);
    ADD_FAILURE() << "accepted; expected: " << fragment;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(RunConfig, DefaultsAreTheCommandLineDefaults) {
  const RunConfig c = configure(paper_section4(), RunSettings{});
  EXPECT_EQ(c.strategy.name, "base");
  EXPECT_EQ(c.model.semantics, model::Semantics::Sync);
  EXPECT_EQ(c.model.latency, 1);
  EXPECT_FALSE(c.model.monitors);
  EXPECT_EQ(c.selection.groups, (std::vector<std::string>{"safety", "stuck"}));
  EXPECT_EQ(c.search.order, checker::SearchOrder::Bfs);
  EXPECT_EQ(c.search.threads, 1u);
  EXPECT_TRUE(c.notes.empty());
}

TEST(RunConfig, RefusesEachUnusableSettingNamingIt) {
  expect_refused({.strategy = "nonesuch"}, "unknown strategy 'nonesuch'");
  expect_refused({.semantics = "eventual"}, "unknown semantics 'eventual'");
  expect_refused({.latency = 0}, "--latency must be between 1 and 255");
  expect_refused({.semantics = "async", .latency = 2}, "--latency applies to --semantics sync");
  expect_refused({.detection = "probe"}, "--detection applies to --strategy detection only");
  expect_refused({.detection = "guess"}, "unknown detection 'guess'");
  expect_refused({.variants = {"leave"}}, "expected KEY=VALUE");
  expect_refused({.variants = {"leave=never"}}, "--variant leave=never");
  expect_refused({.properties = "safety,nonesuch"}, "nonesuch");
  expect_refused({.semantics = "async", .properties = "fact1"}, "do not apply under async");
  expect_refused({.inbox_capacity = -1}, "--inbox-capacity");
  expect_refused({.search = "random"}, "unknown search 'random'");
  expect_refused({.time_limit = -1}, "--time-limit");
  expect_refused({.time_limit = std::numeric_limits<double>::quiet_NaN()}, "--time-limit");
}

TEST(RunConfig, AllUnderAsyncLeavesOutTheClockClaimsAndSaysSo) {
  const auto clock = configure(paper_section4(), {.properties = "all"}).selection.sync_only();
  ASSERT_FALSE(clock.empty());
  const RunConfig c = configure(paper_section4(), {.semantics = "async", .properties = "all"});
  EXPECT_TRUE(c.selection.sync_only().empty());
  for (const std::string& group : clock)
    EXPECT_NE(std::find(c.selection.not_checked.begin(), c.selection.not_checked.end(), group),
              c.selection.not_checked.end())
        << group;
  ASSERT_FALSE(c.notes.empty());
  EXPECT_NE(c.notes.front().find("do not apply under async"), std::string::npos);
}

TEST(RunConfig, MonitorsFollowTheSelectionOrAreKeptOnRequest) {
  EXPECT_TRUE(configure(paper_section4(), {.properties = "fact1"}).model.monitors);
  EXPECT_FALSE(configure(paper_section4(), {.properties = "deadlock"}).model.monitors);
  EXPECT_TRUE(
      configure(paper_section4(), {.properties = "deadlock", .monitors = true}).model.monitors);
}

TEST(RunConfig, ReadingsAreTheFilesThenDetectionThenEachVariantInOrder) {
  model::Scenario s = paper_section4();
  s.readings.leave = model::Leave::WhenAccepted;
  s.readings.stale_help = model::StaleHelp::Expire;
  const RunConfig c = configure(
      std::move(s), {.strategy = "detection",
                     .detection = "probe",
                     .variants = {"leave=immediate", "leave=when-accepted", "stale-help=keep"}});
  EXPECT_EQ(c.model.readings.detection, model::DetectionMode::Probe);
  EXPECT_EQ(c.model.readings.leave, model::Leave::WhenAccepted);   // The last one said.
  EXPECT_EQ(c.model.readings.stale_help, model::StaleHelp::Keep);  // Over the file's.
}

TEST(RunConfig, AReadingOfAnotherSetsRuleIsANoteNotAnError) {
  const RunConfig c = configure(paper_section4(), {.variants = {"feasible-l=found-together"}});
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes.front().find("feasible-l applies to --strategy feasible"), std::string::npos);
}

TEST(RunConfig, InboxCapacityAndBoundsReachTheModelAndTheSearch) {
  const RunConfig c =
      configure(paper_section4(),
                {.inbox_capacity = 3, .max_states = 7, .time_limit = 2.5, .memory_limit_mb = 300});
  EXPECT_EQ(c.scenario.inbox_capacity, 3);
  EXPECT_EQ(c.build().world().scenario().inbox_capacity, 3);
  EXPECT_EQ(c.search.max_states, 7u);
  EXPECT_EQ(c.search.time_limit_seconds, 2.5);
  EXPECT_EQ(c.search.memory_limit_mb, 300u);
}

TEST(RunConfig, DepthFirstSearchRunsOnOneThreadAndSaysSoWhenMoreWereAsked) {
  const RunConfig c = configure(paper_section4(), {.search = "dfs", .threads = 4});
  EXPECT_EQ(c.search.order, checker::SearchOrder::Dfs);
  EXPECT_EQ(c.search.threads, 1u);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes.front().find("--threads 4 ignored"), std::string::npos);
  EXPECT_GE(configure(paper_section4(), {.threads = 0}).search.threads, 1u);  // All cores.
}

TEST(RunConfig, AUsersOwnSetIsUsedAlthoughItSharesARegistryName) {
  model::StrategyTable mine = *model::find_strategy("priority");
  mine.name = "base";  // Named as the registry's, built otherwise.
  const RunConfig c = configure(paper_section4(), mine, {.strategy = "ignored"});
  EXPECT_EQ(c.strategy.handling, mine.handling);
  EXPECT_NE(c.strategy.handling, model::find_strategy("base")->handling);
}

TEST(RunConfig, AnotherScenarioIsBuiltUnderTheSameReading) {
  const RunConfig c = configure(paper_section4(), {.variants = {"stale-help=expire"}});
  model::Scenario other = paper_section4();
  other.name = "other";  // Its own [variants] (none) give way to the configuration's.
  const auto m = c.build(std::move(other));
  EXPECT_EQ(m.world().scenario().name, "other");
  EXPECT_EQ(m.options().readings.stale_help, model::StaleHelp::Expire);
}

}  // namespace
}  // namespace sortcheck::config
