/// The distributed BFS (checker/distributed_explorer.hpp) against the sequential one, on
/// toy systems, over ranks that are threads of this process (`ThreadTransport`): the same
/// collectives as MPI's, without MPI. tests/mpi runs sortcheck-mpi itself under mpirun.

#include <gtest/gtest.h>

#include <algorithm>
#include <barrier>
#include <memory>
#include <thread>
#include <vector>

#include "checker/distributed_explorer.hpp"
#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counter;
using testing::Counters;
using testing::GridWalk;

/// What the ranks share: one slot each per collective, and a barrier around each.
struct Hub {
  explicit Hub(unsigned n) : ranks(n), sync(n), mail(n), values(n), gathered(n) {}
  unsigned ranks;
  std::barrier<> sync;
  std::vector<Outbox> mail;
  std::vector<std::vector<std::uint64_t>> values;
  Outbox gathered;
};

/// `Transport` over threads: write your slot, wait, read the others', wait.
class ThreadTransport final : public Transport {
 public:
  ThreadTransport(Hub& hub, unsigned rank) : hub_(hub), rank_(rank) {}
  [[nodiscard]] unsigned rank() const override { return rank_; }
  [[nodiscard]] unsigned size() const override { return hub_.ranks; }
  void exchange(const Outbox& out, Outbox& in) override {
    hub_.mail[rank_] = out;
    hub_.sync.arrive_and_wait();
    in.resize(hub_.ranks);
    for (unsigned r = 0; r < hub_.ranks; ++r) in[r] = hub_.mail[r][rank_];
    hub_.sync.arrive_and_wait();
  }
  void max(std::span<std::uint64_t> v) override {
    combine(v, [](std::uint64_t a, std::uint64_t b) { return std::max(a, b); });
  }
  void sum(std::span<std::uint64_t> v) override {
    combine(v, [](std::uint64_t a, std::uint64_t b) { return a + b; });
  }
  [[nodiscard]] Outbox gather_all(std::span<const std::uint8_t> mine) override {
    hub_.gathered[rank_].assign(mine.begin(), mine.end());
    hub_.sync.arrive_and_wait();
    Outbox all = hub_.gathered;
    hub_.sync.arrive_and_wait();
    return all;
  }
  void broadcast(unsigned root, std::span<std::uint64_t> v) override {
    if (rank_ == root) hub_.values[root].assign(v.begin(), v.end());
    hub_.sync.arrive_and_wait();
    std::copy(hub_.values[root].begin(), hub_.values[root].end(), v.begin());
    hub_.sync.arrive_and_wait();
  }

 private:
  template <class Op>
  void combine(std::span<std::uint64_t> v, Op op) {
    hub_.values[rank_].assign(v.begin(), v.end());
    hub_.sync.arrive_and_wait();
    for (unsigned r = 0; r < hub_.ranks; ++r)
      if (r != rank_)
        for (std::size_t k = 0; k < v.size(); ++k) v[k] = op(v[k], hub_.values[r][k]);
    hub_.sync.arrive_and_wait();
  }
  Hub& hub_;
  unsigned rank_;
};

/// Runs the distributed search on `ranks` threads; every rank's result, by rank.
template <class M>
std::vector<CheckResult> run_ranks(unsigned ranks, const M& model,
                                   std::span<const Property<M>> props,
                                   const CheckOptions& options = {}) {
  Hub hub(ranks);
  std::vector<CheckResult> results(ranks);
  {
    std::vector<std::jthread> pool;
    for (unsigned r = 0; r < ranks; ++r)
      pool.emplace_back([&, r] {
        ThreadTransport net(hub, r);
        results[r] = explore_distributed(model, props, options, net);
      });
  }
  return results;
}

constexpr std::array<unsigned, 4> rank_counts{1, 2, 3, 4};

bool off_diagonal_40(const GridWalk&, const GridWalk::State& s) { return s.x + s.y != 40; }
bool never_fails(const Counters&, const Counters::State&) { return true; }
bool never(const Counter&, const Counter::State&) { return false; }

TEST(DistributedExplorer, OneRankOverTheLocalTransport) {
  const GridWalk walk{.width = 30, .height = 20};
  LocalTransport net;
  const auto r = explore_distributed(walk, std::span<const Property<GridWalk>>{}, {}, net);
  EXPECT_EQ(r.verdict, Verdict::Holds);
  EXPECT_EQ(r.stats.states, 30u * 20);
}

TEST(DistributedExplorer, SameCountsAsSequentialOnAWholeSpace) {
  const GridWalk walk{.width = 60, .height = 50};
  const auto seq = explore(walk, std::span<const Property<GridWalk>>{});
  for (const unsigned n : rank_counts) {
    for (const auto& r : run_ranks(n, walk, std::span<const Property<GridWalk>>{})) {
      EXPECT_EQ(r.verdict, Verdict::Holds) << n;
      EXPECT_EQ(r.stats.states, seq.stats.states) << n;
      EXPECT_EQ(r.stats.transitions, seq.stats.transitions) << n;
      EXPECT_EQ(r.stats.depth, seq.stats.depth) << n;
      EXPECT_EQ(r.stats.expanded, seq.stats.expanded) << n;
      ASSERT_EQ(r.end_path.size(), seq.end_path.size()) << n;
      const auto run = replay_indices(walk, r.end_path);
      ASSERT_TRUE(run.has_value());
      EXPECT_TRUE(walk.is_valid_end(run->states.back()));
    }
  }
}

TEST(DistributedExplorer, TheSameShortestCounterexampleOnEveryRankCount) {
  // Every state on the diagonal x + y = 40 violates: many candidates on every rank.
  const GridWalk walk{.width = 60, .height = 60};
  const std::array props{
      Property<GridWalk>{"off_diagonal", "test", Expectation::Always, &off_diagonal_40}};
  const std::span<const Property<GridWalk>> span(props);
  const auto first = run_ranks(1, walk, span).front();
  ASSERT_EQ(first.verdict, Verdict::Violated);
  ASSERT_EQ(first.path.size(), 1u + 40);
  EXPECT_EQ(first.stats.depth, 40u);
  const auto path = replay_indices(walk, first.path);
  ASSERT_TRUE(path.has_value());
  EXPECT_FALSE(off_diagonal_40(walk, path->states.back()));
  for (const unsigned n : rank_counts)
    for (const auto& r : run_ranks(n, walk, span)) {
      EXPECT_EQ(r.property, "off_diagonal") << n;
      EXPECT_EQ(r.path, first.path) << n;
      EXPECT_EQ(r.stats.states, first.stats.states) << n;
      EXPECT_EQ(r.stats.transitions, first.stats.transitions) << n;
    }
}

TEST(DistributedExplorer, FindsAStuckState) {
  const Counter counter{.n = 10, .stop = 7};
  const std::array props{Property<Counter>{"stuck", "test", Expectation::AtTerminal, &never}};
  for (const unsigned n : rank_counts) {
    const auto r = run_ranks(n, counter, std::span<const Property<Counter>>(props)).front();
    ASSERT_EQ(r.verdict, Verdict::Violated) << n;
    const auto path = replay_indices(counter, r.path);
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->states.back().value, 7u);
  }
}

TEST(DistributedExplorer, ReductionKeepsTheSequentialCounts) {
  // Wrapping counters: every state lies on cycles of one counter, so the proviso matters.
  for (const bool wrap : {false, true}) {
    const Counters counters{.k = 4, .n = 9, .wrap = wrap};
    const std::array props{Property<Counters>{"ok", "test", Expectation::Always, &never_fails,
                                              /*reads=*/0}};
    const std::span<const Property<Counters>> span(props);
    const auto seq = explore(counters, span, {.reduce = Reduction::Por});
    ASSERT_GT(seq.stats.reduced_expanded, 0u);
    for (const unsigned n : rank_counts) {
      for (const auto& r : run_ranks(n, counters, span, {.reduce = Reduction::Por})) {
        EXPECT_EQ(r.verdict, Verdict::Holds);
        EXPECT_TRUE(r.stats.reduced);
        EXPECT_EQ(r.stats.states, seq.stats.states) << wrap << " " << n;
        EXPECT_EQ(r.stats.transitions, seq.stats.transitions) << wrap << " " << n;
        EXPECT_EQ(r.stats.expanded, seq.stats.expanded) << wrap << " " << n;
        EXPECT_EQ(r.stats.reduced_expanded, seq.stats.reduced_expanded) << wrap << " " << n;
        if (!wrap) {
          const auto run = replay_indices(counters, r.end_path);
          ASSERT_TRUE(run.has_value());
          EXPECT_TRUE(counters.is_valid_end(run->states.back()));
        }
      }
    }
  }
}

TEST(DistributedExplorer, StateBoundGivesIncompleteOnEveryRank) {
  const GridWalk walk{.width = 60, .height = 60};
  for (const unsigned n : rank_counts)
    for (const auto& r :
         run_ranks(n, walk, std::span<const Property<GridWalk>>{}, {.max_states = 500})) {
      EXPECT_EQ(r.verdict, Verdict::Incomplete) << n;
      EXPECT_EQ(r.stop, Stop::MaxStates) << n;
      EXPECT_EQ(r.stats.states, 500u) << n;
    }
}

TEST(DistributedExplorer, AnInterruptOnOneRankStopsThemAll) {
  const GridWalk walk{.width = 400, .height = 400};
  request_stop();  // Every rank polls it; the first round's reduction shares it anyway.
  for (const auto& r : run_ranks(3, walk, std::span<const Property<GridWalk>>{})) {
    EXPECT_EQ(r.verdict, Verdict::Incomplete);
    EXPECT_EQ(r.stop, Stop::Interrupted);
  }
  clear_interrupt();
}

TEST(DistributedExplorer, AModelThatThrowsOnOneRankEndsEveryRankAsAnInternalError) {
  // The state that fails is owned by one rank; the others must not wait for it.
  const testing::FailingWalk walk{{.width = 30, .height = 30}, 7, 5};
  for (const unsigned n : rank_counts)
    for (const bool reduce : {false, true})
      for (const auto& r : run_ranks(n, walk, std::span<const Property<testing::FailingWalk>>{},
                                     {.reduce = reduce ? Reduction::Por : Reduction::None})) {
        EXPECT_EQ(r.verdict, Verdict::Incomplete) << n;
        EXPECT_EQ(r.stop, Stop::InternalError) << n;
        EXPECT_EQ(r.detail, "injected failure") << n;
        const auto run = replay_indices(static_cast<const GridWalk&>(walk), r.path);
        ASSERT_TRUE(run.has_value()) << n;
        EXPECT_EQ(run->states.back(), (GridWalk::State{7, 5})) << n;
      }
}

TEST(DistributedExplorer, AStubbornSetThatFailsHalfWayEndsEveryRankAsAnInternalError) {
  // Its question is already sent when it fails: the answer must find it (once it indexed
  // past the pending sets, a write out of bounds).
  const testing::FailingCounters counters{{.k = 3, .n = 4}};
  for (const unsigned n : rank_counts)
    for (const auto& r :
         run_ranks(n, counters, std::span<const Property<testing::FailingCounters>>{},
                   {.reduce = Reduction::Por})) {
      EXPECT_EQ(r.stop, Stop::InternalError) << n;
      EXPECT_EQ(r.detail, "injected failure") << n;
    }
}

TEST(DistributedExplorer, RefusesWhatItCannotDistribute) {
  const Counters counters{.k = 2, .n = 3};
  const std::array props{
      Property<Counters>{"terminates", "test", Expectation::Terminates, nullptr}};
  LocalTransport net;
  EXPECT_THROW(
      (void)explore_distributed(counters, std::span<const Property<Counters>>(props), {}, net),
      std::invalid_argument);
  EXPECT_THROW((void)explore_distributed(counters, std::span<const Property<Counters>>{},
                                         {.order = SearchOrder::Dfs}, net),
               std::invalid_argument);
}

}  // namespace
}  // namespace sortcheck::checker
