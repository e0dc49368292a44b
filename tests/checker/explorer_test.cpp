#include "checker/explorer.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "checker/path.hpp"
#include "checker/process_memory.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counter;
using testing::GridWalk;

static_assert(TransitionSystem<GridWalk> && StorableSystem<GridWalk>);
static_assert(TransitionSystem<Counter> && StorableSystem<Counter>);

constexpr std::array<SearchOrder, 2> orders{SearchOrder::Bfs, SearchOrder::Dfs};

bool not_at_corner(const GridWalk& m, const GridWalk::State& s) { return !m.is_valid_end(s); }
bool never(const Counter&, const Counter::State&) { return false; }

TEST(Explorer, GridWalkCountsAreKnownUnderBothOrders) {
  const GridWalk walk{.width = 4, .height = 3};
  for (const auto order : orders) {
    const auto r = explore(walk, std::span<const Property<GridWalk>>{}, {.order = order});
    EXPECT_EQ(r.verdict, Verdict::Holds);
    EXPECT_EQ(r.stats.states, 12u);
    EXPECT_EQ(r.stats.transitions, 3u * 3 + 4u * 2);
  }
  const auto bfs =
      explore(walk, std::span<const Property<GridWalk>>{}, {.order = SearchOrder::Bfs});
  EXPECT_EQ(bfs.stats.depth, 5u);  // (3 + 2) steps to the far corner.
}

TEST(Explorer, BfsFindsAShortestCounterexample) {
  const GridWalk walk{.width = 5, .height = 4};
  const std::array props{
      Property<GridWalk>{"not_at_corner", "test", Expectation::Always, &not_at_corner}};
  const auto r = explore(walk, std::span<const Property<GridWalk>>(props));
  ASSERT_EQ(r.verdict, Verdict::Violated);
  EXPECT_EQ(r.property, "not_at_corner");
  ASSERT_EQ(r.path.size(), 1u + 4 + 3);  // Initial index, then 7 steps.
  const auto path = replay_indices(walk, r.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(walk.is_valid_end(path->states.back()));
}

TEST(Explorer, DfsFindsACounterexampleThatReplays) {
  const GridWalk walk{.width = 5, .height = 4};
  const std::array props{
      Property<GridWalk>{"not_at_corner", "test", Expectation::Always, &not_at_corner}};
  const auto r =
      explore(walk, std::span<const Property<GridWalk>>(props), {.order = SearchOrder::Dfs});
  ASSERT_EQ(r.verdict, Verdict::Violated);
  const auto path = replay_indices(walk, r.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(walk.is_valid_end(path->states.back()));
}

TEST(Explorer, SelfLoopOnlyStateIsTerminalAndStuck) {
  const Counter counter{.n = 10, .stop = 7};
  const std::array props{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  for (const auto order : orders) {
    const auto r = explore(counter, std::span<const Property<Counter>>(props), {.order = order});
    ASSERT_EQ(r.verdict, Verdict::Violated);
    const auto path = replay_indices(counter, r.path);
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->states.back().value, 7u);
  }
}

TEST(Explorer, ValidEndIsNotStuck) {
  const Counter counter{.n = 10, .stop = 7, .stop_is_fine = true};
  const std::array props{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  for (const auto order : orders) {
    const auto r = explore(counter, std::span<const Property<Counter>>(props), {.order = order});
    EXPECT_EQ(r.verdict, Verdict::Holds);
    EXPECT_EQ(r.stats.states, 10u);
    EXPECT_EQ(r.stats.transitions, 9u * 2 + 1);  // The self-loop at 7 counts.
  }
}

TEST(Explorer, MaxStatesGivesIncompleteNeverHolds) {
  const GridWalk walk{.width = 10, .height = 10};
  const auto r = explore(walk, std::span<const Property<GridWalk>>{}, {.max_states = 20});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::MaxStates);
  // A bound exactly at the state count is not hit.
  const auto exact = explore(walk, std::span<const Property<GridWalk>>{}, {.max_states = 100});
  EXPECT_EQ(exact.verdict, Verdict::Holds);
}

TEST(Explorer, MaxStatesCountsTheStatesExploredNotOneMore) {
  const GridWalk walk{.width = 10, .height = 10};
  for (const unsigned threads : {1u, 2u}) {
    const auto r = explore(walk, std::span<const Property<GridWalk>>{},
                           {.max_states = 20, .threads = threads});
    EXPECT_EQ(r.stats.states, 20u) << threads;
  }
}

TEST(Explorer, AStopRequestedGivesIncompleteInterruptedOnEveryThreadCount) {
  const GridWalk walk{.width = 100, .height = 100};
  request_stop();
  for (const unsigned threads : {1u, 2u}) {
    const auto r = explore(walk, std::span<const Property<GridWalk>>{}, {.threads = threads});
    EXPECT_EQ(r.verdict, Verdict::Incomplete) << threads;
    EXPECT_EQ(r.stop, Stop::Interrupted) << threads;
  }
  clear_interrupt();
  EXPECT_EQ(explore(walk, std::span<const Property<GridWalk>>{}).verdict, Verdict::Holds);
}

TEST(Explorer, AModelThatThrowsEndsAsAnInternalErrorWithThePathToItsState) {
  const testing::FailingWalk walk{{.width = 6, .height = 6}, 3, 2};
  for (const SearchOrder order : orders)
    for (const unsigned threads : {1u, 2u}) {
      const auto r = explore(walk, std::span<const Property<testing::FailingWalk>>{},
                             {.order = order, .threads = threads});
      EXPECT_EQ(r.verdict, Verdict::Incomplete) << threads;
      EXPECT_EQ(r.stop, Stop::InternalError) << threads;
      EXPECT_EQ(r.detail, "injected failure") << threads;
      const auto run = replay_indices(static_cast<const GridWalk&>(walk), r.path);
      ASSERT_TRUE(run.has_value()) << threads;
      EXPECT_EQ(run->states.back(), (GridWalk::State{3, 2})) << threads;
    }
}

TEST(Explorer, ATimeLimitCountsFromTheOriginGiven) {
  const GridWalk walk{.width = 10, .height = 10};
  // An origin an hour ago: the limit has long passed before the search begins.
  const auto r =
      explore(walk, std::span<const Property<GridWalk>>{},
              {.time_limit_seconds = 60, .time_origin = Clock::now() - std::chrono::hours(1)});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::TimeLimit);
}

TEST(Progress, OnATerminalRewritesOneLineAndElsewherePrintsLines) {
  const auto start = Clock::now();
  const auto two_lines = [&](std::FILE* out) {
    detail::Progress p(out, start, "priority");
    p.maybe_print(start + std::chrono::seconds(1), 10, 1, 5);
    p.maybe_print(start + std::chrono::seconds(2), 20, 2, 5);
  };  // The destructor ends an open line.
  int terminal = -1, side = -1;
  ASSERT_EQ(openpty(&terminal, &side, nullptr, nullptr, nullptr), 0);
  std::FILE* tty = fdopen(side, "w");
  ASSERT_NE(tty, nullptr);
  two_lines(tty);
  std::fclose(tty);
  std::string shown;
  char chunk[512];
  for (ssize_t n; (n = read(terminal, chunk, sizeof chunk)) > 0;)  // Ends with EIO: closed.
    shown.append(chunk, static_cast<std::size_t>(n));
  close(terminal);
  EXPECT_NE(shown.find("\r\033[Kprogress [priority]: 10 states"), std::string::npos) << shown;
  EXPECT_NE(shown.find("\r\033[Kprogress [priority]: 20 states"), std::string::npos) << shown;
  // One line: no newline before the last update, one after it (a terminal may add '\r').
  EXPECT_EQ(shown.find('\n'), shown.rfind('\n')) << shown;
  EXPECT_GT(shown.find('\n'), shown.find("20 states")) << shown;

  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  two_lines(log);
  std::rewind(log);
  std::string logged(4096, '\0');
  logged.resize(std::fread(logged.data(), 1, logged.size(), log));
  std::fclose(log);
  EXPECT_EQ(logged.find('\r'), std::string::npos) << logged;
  EXPECT_EQ(std::count(logged.begin(), logged.end(), '\n'), 2) << logged;
  EXPECT_TRUE(logged.starts_with("progress [priority]: 10 states")) << logged;
}

TEST(Bounds, AMemoryLimitInMebibytesSaturatesRatherThanWraps) {
  EXPECT_EQ(mib_to_bytes(300), 300u << 20);
  EXPECT_EQ(mib_to_bytes(std::uint64_t{1} << 44), std::numeric_limits<std::uint64_t>::max());
}

TEST(Explorer, TimeLimitGivesIncomplete) {
  const GridWalk walk{.width = 3000, .height = 3000};
  const auto r = explore(walk, std::span<const Property<GridWalk>>{}, {.time_limit_seconds = 0.05});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::TimeLimit);
}

TEST(Explorer, MemoryLimitGivesIncomplete) {
  const GridWalk walk{.width = 3000, .height = 3000};
  const auto r = explore(walk, std::span<const Property<GridWalk>>{}, {.memory_limit_mb = 1});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::MemoryLimit);
}

TEST(Explorer, AMemoryLimitRefusesTheIndexDoublingThatWouldPassIt) {
  // The store's hash index doubles in one step, old and new table held at once. With the
  // limit 1 MiB above what the store holds just before its 2^20-slot index doubles (8 MiB
  // more), that doubling must be refused, not made and noticed afterwards.
  const GridWalk walk{.width = 3000, .height = 3000};
  const std::span<const Property<GridWalk>> none;
  const std::uint64_t base = current_rss_bytes();
  const auto before = explore(walk, none, {.max_states = 786'000});
  const std::uint64_t mib = 1 << 20;
  const std::uint64_t limit_mb = (base + before.stats.store_bytes + mib) / mib + 1;
  const auto r = explore(walk, none, {.memory_limit_mb = limit_mb});
  EXPECT_EQ(r.verdict, Verdict::Incomplete);
  EXPECT_EQ(r.stop, Stop::MemoryLimit);
  // 3/4 of 2^20 slots, and the one state whose insertion asked for the doubling: it was not
  // made. (The resident set may pass the limit a little earlier, stopping the search first.)
  EXPECT_LE(r.stats.states, 786'433u);
  EXPECT_LT(r.stats.store_bytes, before.stats.store_bytes + 4 * mib);
}

TEST(ReplayIndices, RejectsAnIndexThatNamesNoAction) {
  const GridWalk walk{.width = 2, .height = 2};
  std::string why;
  const std::vector<std::uint32_t> bad{0, 0, 0, 5};
  EXPECT_FALSE(replay_indices(walk, bad, &why).has_value());
  EXPECT_NE(why.find("no action"), std::string::npos);
  const std::vector<std::uint32_t> no_init{3};
  EXPECT_FALSE(replay_indices(walk, no_init, &why).has_value());
}

}  // namespace
}  // namespace sortcheck::checker
