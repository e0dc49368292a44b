/// RunConfig: one validation of a run's settings, whatever gives them (command line, trace
/// header, family file, the C++ API).

#include "config/run_config.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  expect_refused({.semantics = "async", .properties = "fact1,lemma1"},
                 "--property lemma1: read off");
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

TEST(RunConfig, Fact1UnderAsyncIsItsHappensBeforeForm) {
  const auto names = [](const RunConfig& c) {
    std::vector<std::string> out;
    for (const auto& p : c.selection.properties) out.emplace_back(p.name);
    return out;
  };
  const RunConfig async =
      configure(paper_section4(), {.semantics = "async", .properties = "fact1"});
  EXPECT_EQ(names(async), (std::vector<std::string>{"fact1_concurrent", "safety_channel_bound",
                                                    "safety_protocol_consistent"}));
  EXPECT_TRUE(async.model.monitors);
  const RunConfig sync = configure(paper_section4(), {.properties = "fact1"});
  EXPECT_EQ(names(sync).front(), "fact1");
  const RunConfig all = configure(paper_section4(), {.semantics = "async", .properties = "all"});
  EXPECT_EQ(all.selection.not_checked, (std::vector<std::string>{"lemma1"}));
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

TEST(RunConfig, ThreadCountsPastTheCapAreRefusedBeforeAnyThreadStarts) {
  expect_refused({.threads = max_threads + 1}, "--threads must be between 0 (every core) and 256");
  expect_refused({.threads = 4'294'967'295u}, "--threads");
  EXPECT_EQ(configure(paper_section4(), {.threads = max_threads}).search.threads, max_threads);
  EXPECT_LE(configure(paper_section4(), {.threads = 0}).search.threads, max_threads);
  EXPECT_THROW((void)thread_count(100'000, "--threads"), ConfigError);
}

TEST(RunConfig, ASwarmRefusesAnExactStoreNamedRatherThanRunningBitstate) {
  expect_refused({.time_limit = 5, .store = "exact", .store_named = true, .swarm = 1},
                 "--swarm runs bitstate workers");
  const RunConfig c = configure(paper_section4(), {.time_limit = 5, .swarm = 1});  // No --store.
  EXPECT_EQ(c.search.store, checker::StoreKind::Bitstate);
}

TEST(RunConfig, BitArraysThatCannotFitAreRefusedSayingWhatTheyNeedAndWhatThereIs) {
  // 2^30 bits: 128 MiB, past a 64 MB --memory-limit.
  expect_refused({.memory_limit_mb = 64, .store = "bitstate"},
                 "--bits 30: the bit array of 2^30 bits needs 128 MiB, more than the");
  expect_refused({.memory_limit_mb = 64, .store = "bitstate"}, "--memory-limit leaves");
  // A swarm has one array per worker and one more: 3 x 16 MiB past 40 MB.
  expect_refused(
      {.time_limit = 5, .memory_limit_mb = 40, .bits = 27, .swarm = 2},
      "--bits 27 --swarm 2: the bit arrays of 2^27 bits (one per worker, one for the coverage "
      "estimate) need 48 MiB");
  // 257 arrays of 8 GiB: past any machine's physical memory.
  expect_refused({.time_limit = 5, .bits = 36, .swarm = 256}, "of physical memory this machine has");
  EXPECT_NO_THROW((void)configure(paper_section4(), {.memory_limit_mb = 64, .store = "bitstate",
                                                     .bits = 20}));
}

TEST(RunConfig, BitArraysPastTheAddressSpaceLimitAreRefused) {
  // RLIMIT_AS (ulimit -v) 768 MiB above what this process maps: 2^33 bits (1 GiB) do not
  // fit, 2^32 bits (512 MiB) do. calloc used to fail inside the search (std::bad_alloc).
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &old), 0);
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  ASSERT_NE(f, nullptr);
  unsigned long pages = 0;
  ASSERT_EQ(std::fscanf(f, "%lu", &pages), 1);
  std::fclose(f);
  const auto mapped = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE));
  rlimit tight = old;
  tight.rlim_cur = mapped + (rlim_t{3} << 28);  // 768 MiB more.
  ASSERT_EQ(setrlimit(RLIMIT_AS, &tight), 0);
  std::string refused;
  try {
    (void)configure(paper_section4(), {.store = "bitstate", .bits = 33});
  } catch (const ConfigError& e) {
    refused = e.what();
  }
  bool fits = true;
  try {
    (void)configure(paper_section4(), {.store = "bitstate", .bits = 32});
  } catch (const ConfigError&) {
    fits = false;
  }
  ASSERT_EQ(setrlimit(RLIMIT_AS, &old), 0);
  EXPECT_NE(refused.find("needs 1.0 GiB, more than the"), std::string::npos) << refused;
  EXPECT_NE(refused.find("of address space left under the process's limit (ulimit -v)"),
            std::string::npos)
      << refused;
  EXPECT_TRUE(fits);
}

}  // namespace
}  // namespace sortcheck::config
