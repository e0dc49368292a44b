/// The approximate stores and searches (checker/approximate_store.hpp,
/// checker/approximate_explorer.hpp) on toy systems: they never report Holds, a store too
/// small misses states and says so, a violation they find replays, and on spaces they
/// cover they count what the exact search counts.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <thread>
#include <vector>

#include "checker/approximate_store.hpp"
#include "checker/explorer.hpp"
#include "checker/hash.hpp"
#include "checker/path.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counter;
using testing::Counters;
using testing::GridWalk;

bool not_at_corner(const GridWalk& m, const GridWalk::State& s) { return !m.is_valid_end(s); }
bool anywhere(const GridWalk&, const GridWalk::State&) { return true; }
bool never(const Counter&, const Counter::State&) { return false; }
bool counters_anywhere(const Counters&, const Counters::State&) { return true; }
bool counters_never(const Counters&, const Counters::State&) { return false; }

constexpr std::array<StoreKind, 2> stores{StoreKind::HashCompaction, StoreKind::Bitstate};

TEST(HashCompactionSet, KeepsEveryHashThroughGrowthAndBoundsWhatItMayMiss) {
  HashCompactionSet set;
  for (std::uint64_t i = 1; i <= 200'000; ++i) ASSERT_TRUE(set.insert(mix64(i)));
  for (std::uint64_t i = 1; i <= 200'000; ++i) ASSERT_FALSE(set.insert(mix64(i)));
  EXPECT_EQ(set.size(), 200'000u);
  EXPECT_DOUBLE_EQ(set.expected_omitted(), 200'000.0 * 199'999.0 / std::ldexp(1.0, 65));
  EXPECT_TRUE(set.insert(0));  // Hash 0 is kept too (as 1: the empty slot is 0).
  EXPECT_FALSE(set.insert(1));
}

TEST(HashCompactionSet, DoesNotGrowPastItsMemoryLimitButSaysFull) {
  HashCompactionSet set(1);  // One byte: the first growth would pass it.
  std::uint64_t fresh = 0;
  for (std::uint64_t i = 1; i <= 100'000; ++i) fresh += set.insert(mix64(i)) ? 1 : 0;
  EXPECT_TRUE(set.full());
  EXPECT_EQ(fresh, set.size());
  EXPECT_EQ(set.size(), (std::uint64_t{1} << 16) * 3 / 4);
}

TEST(ApproximateSearch, AHashTableThatCannotGrowStopsTheSearchAtItsMemoryLimit) {
  const GridWalk walk{.width = 400, .height = 400};
  const std::array props{Property<GridWalk>{"anywhere", "test", Expectation::Always, &anywhere}};
  const auto r = explore(walk, std::span<const Property<GridWalk>>(props),
                         {.memory_limit_mb = 1, .store = StoreKind::HashCompaction});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::MemoryLimit);
}

TEST(BitstateSet, ATooSmallArrayTakesNewStatesForSeenAndEstimatesHowMany) {
  BitstateSet roomy(30, 1), tiny(10, 1);
  std::uint64_t tiny_fresh = 0;
  for (std::uint64_t i = 0; i < 5'000; ++i) {
    EXPECT_TRUE(roomy.insert(mix64(i)));
    tiny_fresh += tiny.insert(mix64(i)) ? 1 : 0;
  }
  for (std::uint64_t i = 0; i < 5'000; ++i) EXPECT_FALSE(roomy.insert(mix64(i)));
  EXPECT_EQ(roomy.size(), 5'000u);
  EXPECT_LT(roomy.expected_omitted(), 1e-9);
  EXPECT_LT(tiny_fresh, 1'024u);  // 1024 bits cannot tell 5000 states apart.
  EXPECT_GT(tiny.fill(), 0.99);
  EXPECT_GT(tiny.expected_omitted(), 1.0);
}

TEST(ApproximateSearch, CoversASmallSpaceAsTheExactSearchDoesButNeverSaysHolds) {
  const GridWalk walk{.width = 30, .height = 20};
  const std::array props{Property<GridWalk>{"anywhere", "test", Expectation::Always, &anywhere}};
  const auto exact = explore(walk, std::span<const Property<GridWalk>>(props));
  ASSERT_EQ(exact.verdict, Verdict::Holds);
  for (const auto store : stores) {
    const auto r = explore(walk, std::span<const Property<GridWalk>>(props), {.store = store});
    EXPECT_EQ(r.verdict, Verdict::Incomplete);
    EXPECT_EQ(r.stop, Stop::Approximate);
    EXPECT_EQ(r.stats.states, exact.stats.states);
    EXPECT_EQ(r.stats.transitions, exact.stats.transitions);
    EXPECT_EQ(r.stats.depth, exact.stats.depth);
    ASSERT_TRUE(r.approximation.has_value());
    EXPECT_EQ(r.approximation->store, store);
    EXPECT_LT(r.approximation->expected_omitted, 1e-6);
  }
}

TEST(ApproximateSearch, ABitstateStoreTooSmallMissesStatesAndSaysSo) {
  const GridWalk walk{.width = 100, .height = 100};
  const std::array props{Property<GridWalk>{"anywhere", "test", Expectation::Always, &anywhere}};
  const auto r = explore(walk, std::span<const Property<GridWalk>>(props),
                         {.store = StoreKind::Bitstate, .bitstate_log2_bits = 10});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_LT(r.stats.states, 10'000u);
  EXPECT_GT(r.approximation->expected_omitted, 1.0);
  EXPECT_DOUBLE_EQ(r.approximation->omission_probability(), 1.0);
}

TEST(ApproximateSearch, FindsViolationsThatReplay) {
  const GridWalk walk{.width = 12, .height = 9};
  const std::array corner{
      Property<GridWalk>{"not_at_corner", "test", Expectation::Always, &not_at_corner}};
  const Counter counter{.n = 10, .stop = 7};
  const std::array stuck{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  for (const auto store : stores) {
    const auto r = explore(walk, std::span<const Property<GridWalk>>(corner), {.store = store});
    ASSERT_EQ(r.verdict, Verdict::Violated);
    EXPECT_EQ(r.property, "not_at_corner");
    const auto path = replay_indices(walk, r.path);
    ASSERT_TRUE(path.has_value());
    EXPECT_TRUE(walk.is_valid_end(path->states.back()));
    EXPECT_EQ(r.path.size(), 1u + 11 + 8);

    const auto s = explore(counter, std::span<const Property<Counter>>(stuck), {.store = store});
    ASSERT_EQ(s.verdict, Verdict::Violated);
    const auto stuck_path = replay_indices(counter, s.path);
    ASSERT_TRUE(stuck_path.has_value());
    EXPECT_EQ(stuck_path->states.back().value, 7u);
  }
}

TEST(ApproximateSearch, ReducesAsTheExactDepthFirstSearchDoes) {
  const Counters counters{.k = 3, .n = 6};
  const std::array props{
      Property<Counters>{"anywhere", "test", Expectation::Always, &counters_anywhere, 0}};
  const auto exact = explore(counters, std::span<const Property<Counters>>(props),
                             {.order = SearchOrder::Dfs, .reduce = Reduction::Por});
  ASSERT_EQ(exact.verdict, Verdict::Holds);
  ASSERT_LT(exact.stats.states, 6u * 6 * 6);
  const auto r = explore(counters, std::span<const Property<Counters>>(props),
                         {.reduce = Reduction::Por, .store = StoreKind::HashCompaction});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_TRUE(r.stats.reduced);
  EXPECT_EQ(r.stats.states, exact.stats.states);
  EXPECT_EQ(r.stats.reduced_expanded, exact.stats.reduced_expanded);
}

TEST(ApproximateSearch, MaxStatesStopsItAtThatMany) {
  const GridWalk walk{.width = 30, .height = 20};
  const std::array props{Property<GridWalk>{"anywhere", "test", Expectation::Always, &anywhere}};
  const auto r = explore(walk, std::span<const Property<GridWalk>>(props),
                         {.max_states = 100, .store = StoreKind::HashCompaction});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::MaxStates);
  EXPECT_EQ(r.stats.states, 100u);
}

TEST(Swarm, FindsAViolationThatReplays) {
  const Counter counter{.n = 50, .stop = 37};
  const std::array stuck{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  const auto r = explore(counter, std::span<const Property<Counter>>(stuck),
                         {.time_limit_seconds = 30,
                          .store = StoreKind::Bitstate,
                          .bitstate_log2_bits = 16,
                          .swarm = 2});
  ASSERT_EQ(r.verdict, Verdict::Violated);
  const auto path = replay_indices(counter, r.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->states.back().value, 37u);
  EXPECT_EQ(r.approximation->swarm, 2u);
}

TEST(Swarm, EndsIncompleteAtItsTimeLimitAndEstimatesTheStatesCovered) {
  const GridWalk walk{.width = 40, .height = 25};
  const std::array props{Property<GridWalk>{"anywhere", "test", Expectation::Always, &anywhere}};
  const auto r = explore(walk, std::span<const Property<GridWalk>>(props),
                         {.time_limit_seconds = 0.3,
                          .store = StoreKind::Bitstate,
                          .bitstate_log2_bits = 20,
                          .swarm = 2});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::TimeLimit);
  ASSERT_TRUE(r.approximation.has_value());
  EXPECT_GE(r.approximation->swarm_runs, 2u);
  // Every run covers the whole space; together they cover it once.
  EXPECT_NEAR(r.approximation->covered_states, 1000.0, 20.0);
}

TEST(Swarm, AStopThatCutsAnExpansionShortIsNoStuckState) {
  // No state of wrapping counters is terminal, so "stuck" cannot fail. When one worker's
  // time limit stops the others mid-expansion, a cut-short state used to be judged as
  // terminal and reported stuck (in most of these runs, before the fix).
  const Counters counters{.k = 4, .n = 64, .wrap = true};
  const std::array stuck{
      Property<Counters>{"stuck", "test", Expectation::AtTerminal, &counters_never, 0}};
  for (std::uint64_t run = 0; run < 12; ++run) {
    const auto r = explore(counters, std::span<const Property<Counters>>(stuck),
                           {.time_limit_seconds = 0.1,
                            .store = StoreKind::Bitstate,
                            .bitstate_log2_bits = 24,
                            .swarm = 8,
                            .seed = run * 1000 + 1});
    ASSERT_EQ(r.verdict, Verdict::Incomplete) << "run " << run << ": " << r.property;
  }
}

TEST(CoverageBits, CountsTheBitsItSetsAsAScanOfTheArrayDoes) {
  // Four threads add overlapping hashes at once: each bit is counted once, by the add that
  // flips it, so the count is the scan's (and the estimate is the one the scan gave).
  CoverageBits coverage(14);
  std::vector<std::thread> threads;
  for (std::uint64_t t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::uint64_t i = 0; i < 20'000; ++i) coverage.add(mix64(i + 5'000 * t));
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(coverage.bits_set(), coverage.scanned_bits_set());
  EXPECT_GT(coverage.bits_set(), 10'000u);
  const double m = std::ldexp(1.0, 14), x = static_cast<double>(coverage.scanned_bits_set());
  EXPECT_DOUBLE_EQ(coverage.estimated_states(), -m * std::log1p(-x / m));
}

TEST(Swarm, EndsWithinItsTimeLimitWithoutScanningALargeArray) {
#ifndef NDEBUG
  GTEST_SKIP() << "timed: the Release build's (a Debug build touches the pages far slower)";
#endif
  // 2^32 bits: the coverage estimate once scanned 512 MiB after the search (3.3 s past the
  // limit); it is now counted as bits are set.
  const GridWalk walk{.width = 40, .height = 25};
  const std::array props{Property<GridWalk>{"anywhere", "test", Expectation::Always, &anywhere}};
  const auto r = explore(walk, std::span<const Property<GridWalk>>(props),
                         {.time_limit_seconds = 0.2,
                          .store = StoreKind::Bitstate,
                          .bitstate_log2_bits = 32,
                          .swarm = 2});
  EXPECT_EQ(r.stop, Stop::TimeLimit);
  EXPECT_LT(r.stats.seconds, 2.0);  // Room for a loaded machine; the scan took 3.3 s.
  // Fresh pages of so large an array are slow to touch: a run may not cover the space.
  EXPECT_GT(r.approximation->covered_states, 0.0);
  EXPECT_LT(r.approximation->covered_states, 1020.0);
}

TEST(Swarm, AModelThatThrowsInAWorkerEndsAsAnInternalErrorWithThePathToItsState) {
  // The exception once left the worker's thread: std::terminate.
  const testing::FailingWalk walk{{.width = 6, .height = 6}, 3, 2};
  for (const unsigned swarm : {3u, 1u, 0u}) {
    const auto r = explore(walk, std::span<const Property<testing::FailingWalk>>{},
                           {.time_limit_seconds = 30,
                            .store = StoreKind::Bitstate,
                            .bitstate_log2_bits = 16,
                            .swarm = swarm});
    EXPECT_EQ(r.verdict, Verdict::Incomplete) << swarm;
    EXPECT_EQ(r.stop, Stop::InternalError) << swarm;
    EXPECT_EQ(r.detail, "injected failure") << swarm;
    ASSERT_TRUE(r.approximation.has_value()) << swarm;
    const auto run = replay_indices(static_cast<const GridWalk&>(walk), r.path);
    ASSERT_TRUE(run.has_value()) << swarm;
    EXPECT_EQ(run->states.back(), (GridWalk::State{3, 2})) << swarm;
  }
}

}  // namespace
}  // namespace sortcheck::checker
