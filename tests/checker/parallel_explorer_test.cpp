/// The parallel BFS (CheckOptions::threads > 1) against the sequential one, on toy systems
/// whose BFS levels are wide enough to be shared; and the concurrent stores alone.

#include <gtest/gtest.h>

#include <set>
#include <thread>
#include <vector>

#include "checker/concurrent_state_store.hpp"
#include "checker/concurrent_tree_store.hpp"
#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counter;
using testing::Counters;
using testing::GridWalk;

constexpr std::array<unsigned, 3> thread_counts{1, 2, 4};

bool off_diagonal_40(const GridWalk&, const GridWalk::State& s) { return s.x + s.y != 40; }
bool never_fails(const Counters&, const Counters::State&) { return true; }
bool never(const Counter&, const Counter::State&) { return false; }

TEST(ParallelExplorer, SameCountsAsSequentialOnAWholeSpace) {
  const GridWalk walk{.width = 90, .height = 70};
  const auto seq = explore(walk, std::span<const Property<GridWalk>>{});
  ASSERT_EQ(seq.verdict, Verdict::Holds);
  ASSERT_EQ(seq.stats.states, 90u * 70);
  for (const unsigned t : thread_counts) {
    const auto r = explore(walk, std::span<const Property<GridWalk>>{}, {.threads = t});
    EXPECT_EQ(r.verdict, Verdict::Holds) << t;
    EXPECT_EQ(r.stats.states, seq.stats.states) << t;
    EXPECT_EQ(r.stats.transitions, seq.stats.transitions) << t;
    EXPECT_EQ(r.stats.depth, seq.stats.depth) << t;
    EXPECT_EQ(r.stats.threads, t) << t;
    ASSERT_EQ(r.end_path.size(), seq.end_path.size()) << t;  // A shortest finishing run.
    const auto run = replay_indices(walk, r.end_path);
    ASSERT_TRUE(run.has_value());
    EXPECT_TRUE(walk.is_valid_end(run->states.back()));
  }
}

TEST(ParallelExplorer, ReportsAShortestCounterexampleThatReplays) {
  // Every state on the diagonal x + y = 40 violates: many candidates in one level.
  const GridWalk walk{.width = 60, .height = 60};
  const std::array props{
      Property<GridWalk>{"off_diagonal", "test", Expectation::Always, &off_diagonal_40}};
  for (const unsigned t : thread_counts) {
    for (int repeat = 0; repeat < 3; ++repeat) {
      const auto r = explore(walk, std::span<const Property<GridWalk>>(props), {.threads = t});
      ASSERT_EQ(r.verdict, Verdict::Violated);
      EXPECT_EQ(r.property, "off_diagonal");
      ASSERT_EQ(r.path.size(), 1u + 40);
      EXPECT_EQ(r.stats.depth, 40u);
      const auto path = replay_indices(walk, r.path);
      ASSERT_TRUE(path.has_value());
      EXPECT_FALSE(off_diagonal_40(walk, path->states.back()));
    }
  }
}

TEST(ParallelExplorer, FindsAStuckState) {
  const Counter counter{.n = 10, .stop = 7};
  const std::array props{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  for (const unsigned t : thread_counts) {
    const auto r = explore(counter, std::span<const Property<Counter>>(props), {.threads = t});
    ASSERT_EQ(r.verdict, Verdict::Violated);
    const auto path = replay_indices(counter, r.path);
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->states.back().value, 7u);
  }
}

TEST(ParallelExplorer, ReductionKeepsTheSequentialCounts) {
  // Wrapping counters: every state lies on cycles of one counter, so the proviso matters.
  for (const bool wrap : {false, true}) {
    const Counters counters{.k = 4, .n = 9, .wrap = wrap};
    const std::array props{Property<Counters>{"ok", "test", Expectation::Always, &never_fails,
                                              /*reads=*/0}};
    const std::span<const Property<Counters>> span(props);
    const auto full = explore(counters, span);
    const auto seq = explore(counters, span, {.reduce = Reduction::Por});
    ASSERT_TRUE(seq.stats.reduced);
    ASSERT_GT(seq.stats.reduced_expanded, 0u);
    if (!wrap) {
      ASSERT_LT(seq.stats.states, full.stats.states);
    }
    for (const unsigned t : thread_counts) {
      const auto r = explore(counters, span, {.reduce = Reduction::Por, .threads = t});
      EXPECT_EQ(r.verdict, Verdict::Holds);
      EXPECT_EQ(r.stats.states, seq.stats.states) << wrap << " " << t;
      EXPECT_EQ(r.stats.transitions, seq.stats.transitions) << wrap << " " << t;
      EXPECT_EQ(r.stats.reduced_expanded, seq.stats.reduced_expanded) << wrap << " " << t;
      if (!wrap) {
        const auto run = replay_indices(counters, r.end_path);
        ASSERT_TRUE(run.has_value());
        EXPECT_TRUE(counters.is_valid_end(run->states.back()));
      }
    }
  }
}

TEST(ParallelExplorer, TerminationAgreesWithTheSequentialSearch) {
  for (const bool wrap : {false, true}) {  // Holds; else a livelock of unfinished states.
    const Counters counters{.k = 3, .n = 12, .wrap = wrap};
    const std::array props{
        Property<Counters>{"terminates", "test", Expectation::Terminates, nullptr}};
    const std::span<const Property<Counters>> span(props);
    const auto seq = explore(counters, span);
    ASSERT_EQ(seq.verdict, wrap ? Verdict::Violated : Verdict::Holds);
    for (const unsigned t : thread_counts) {
      const auto r = explore(counters, span, {.threads = t});
      EXPECT_EQ(r.verdict, seq.verdict) << t;
      EXPECT_EQ(r.stats.states, seq.stats.states) << t;
      EXPECT_EQ(r.cycle_start.has_value(), seq.cycle_start.has_value()) << t;
      if (r.verdict == Verdict::Violated) {
        EXPECT_TRUE(replay_indices(counters, r.path)) << t;
      }
    }
  }
}

TEST(ParallelExplorer, BoundsGiveIncomplete) {
  const GridWalk walk{.width = 3000, .height = 3000};
  const auto capped =
      explore(walk, std::span<const Property<GridWalk>>{}, {.max_states = 5000, .threads = 2});
  EXPECT_EQ(capped.verdict, Verdict::Incomplete);
  EXPECT_EQ(capped.stop, Stop::MaxStates);
  const auto timed = explore(walk, std::span<const Property<GridWalk>>{},
                             {.time_limit_seconds = 0.05, .threads = 2});
  EXPECT_EQ(timed.verdict, Verdict::Incomplete);
  EXPECT_EQ(timed.stop, Stop::TimeLimit);
  const GridWalk small{.width = 100, .height = 100};
  const auto exact =
      explore(small, std::span<const Property<GridWalk>>{}, {.max_states = 10'000, .threads = 2});
  EXPECT_EQ(exact.verdict, Verdict::Holds);  // A bound exactly at the state count is not hit.
}

std::vector<std::uint8_t> key(std::uint32_t i) {
  std::vector<std::uint8_t> k(5 + i % 13, 0xCD);
  for (std::size_t b = 0; b < 4; ++b) k[b] = static_cast<std::uint8_t>(i >> (8 * b));
  return k;
}

TEST(ConcurrentStateStore, OverlappingInsertsGiveOneDenseIdPerState) {
  constexpr std::uint32_t n = 200'000;
  constexpr unsigned workers = 4;
  ConcurrentStateStore store(workers);
  std::vector<std::vector<StateId>> seen(workers, std::vector<StateId>(n, no_state));
  std::vector<std::uint32_t> fresh_count(workers, 0);
  {
    std::vector<std::jthread> pool;
    for (unsigned w = 0; w < workers; ++w)
      pool.emplace_back([&, w] {
        for (std::uint32_t j = 0; j < n; ++j) {
          const std::uint32_t i = (j * 7919u + w * 104729u) % n;  // Each worker's own order.
          const auto [id, fresh] = store.insert(w, key(i), {no_state, i});
          seen[w][i] = id;
          fresh_count[w] += fresh ? 1 : 0;
        }
      });
  }
  ASSERT_EQ(store.size(), n);
  EXPECT_EQ(fresh_count[0] + fresh_count[1] + fresh_count[2] + fresh_count[3], n);
  std::set<StateId> ids;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (unsigned w = 1; w < workers; ++w) ASSERT_EQ(seen[w][i], seen[0][i]);
    const StateId id = seen[0][i];
    ASSERT_LT(id, n);
    ids.insert(id);
    const auto b = store.bytes(id);
    ASSERT_EQ(std::vector<std::uint8_t>(b.begin(), b.end()), key(i));
    ASSERT_EQ(store.parent(id).action, i);
  }
  EXPECT_EQ(ids.size(), n);
  EXPECT_GT(store.payload_bytes(), 0u);
  EXPECT_GE(store.memory_bytes(), store.payload_bytes());
}

/// State i in three parts that many states share: 1-3 bytes, 0-10 bytes, 4 bytes.
std::vector<std::uint8_t> parted(std::uint32_t i, std::vector<std::uint32_t>& ends) {
  std::vector<std::uint8_t> k(1 + i % 3, static_cast<std::uint8_t>(i % 7));
  ends = {static_cast<std::uint32_t>(k.size())};
  k.insert(k.end(), i % 11, static_cast<std::uint8_t>(i % 5));
  ends.push_back(static_cast<std::uint32_t>(k.size()));
  for (std::size_t b = 0; b < 4; ++b) k.push_back(static_cast<std::uint8_t>((i / 77) >> (8 * b)));
  ends.push_back(static_cast<std::uint32_t>(k.size()));
  return k;
}

TEST(ConcurrentTreeStore, OverlappingInsertsGiveOneDenseIdPerState) {
  constexpr std::uint32_t n = 100'000;
  constexpr unsigned workers = 4;
  ConcurrentTreeStore store(3, workers);
  std::vector<std::vector<StateId>> seen(workers, std::vector<StateId>(n, no_state));
  std::vector<std::uint32_t> fresh_count(workers, 0);
  {
    std::vector<std::jthread> pool;
    for (unsigned w = 0; w < workers; ++w)
      pool.emplace_back([&, w] {
        std::vector<std::uint32_t> ends;
        std::vector<std::uint8_t> out;
        for (std::uint32_t j = 0; j < n; ++j) {
          const std::uint32_t i = (j * 7919u + w * 104729u) % n;  // Each worker's own order.
          const auto bytes = parted(i, ends);
          const auto [id, fresh] = store.insert(w, bytes, ends, {no_state, i});
          seen[w][i] = id;
          fresh_count[w] += fresh ? 1 : 0;
          // Now and then a new base, as an expansion reads one: later inserts skip the
          // parts they share with it.
          if (j % 16 == 0) store.read(w, id, out);
        }
      });
  }
  ASSERT_EQ(store.size(), n);
  EXPECT_EQ(fresh_count[0] + fresh_count[1] + fresh_count[2] + fresh_count[3], n);
  std::set<StateId> ids;
  std::vector<std::uint32_t> ends;
  std::vector<std::uint8_t> out;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (unsigned w = 1; w < workers; ++w) ASSERT_EQ(seen[w][i], seen[0][i]);
    const StateId id = seen[0][i];
    ASSERT_LT(id, n);
    ids.insert(id);
    store.read(0, id, out);
    const auto bytes = parted(i, ends);
    ASSERT_EQ(out, bytes);
    ASSERT_EQ(store.parent(id).action, i);
    // Inserted again from its own base, and from another's: found, never new.
    ASSERT_EQ(store.insert(0, out, ends, {}), std::pair(id, false));
    ASSERT_EQ(store.insert(1, out, ends, {}), std::pair(id, false));
  }
  EXPECT_EQ(ids.size(), n);
  store.reclaim();
  EXPECT_GT(store.payload_bytes(), 0u);
  EXPECT_GE(store.memory_bytes(), store.payload_bytes());
}

}  // namespace
}  // namespace sortcheck::checker
