/// Checkpoints: a search stopped and resumed reaches the verdict and counts of one that was
/// not, under both orders, with termination's edges; a checkpoint of another search, or a
/// damaged one, is refused.
#include "checker/checkpoint.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "checker/explorer.hpp"
#include "tests/checker/toy_systems.hpp"

namespace sortcheck::checker {
namespace {

using testing::Counters;

/// Asks for a stop (as SIGINT would) at its 500th call: the search stops between two
/// expansions and saves its checkpoint.
int calls = 0;
bool stop_at_500(const Counters&, const Counters::State&) {
  if (++calls == 500) request_stop();
  return true;
}

[[nodiscard]] std::string path(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(Checkpoint, AStoppedSearchResumedReachesTheUninterruptedVerdictAndCounts) {
  for (const bool wrap : {false, true}) {  // Termination holds; else a livelock.
    for (const SearchOrder order : {SearchOrder::Bfs, SearchOrder::Dfs}) {
      const Counters counters{.k = 3, .n = 14, .wrap = wrap};
      const std::array stopping{
          Property<Counters>{"stop", "test", Expectation::Always, &stop_at_500},
          Property<Counters>{"terminates", "test", Expectation::Terminates, nullptr}};
      const std::array plain{stopping[1]};
      const auto whole =
          explore(counters, std::span<const Property<Counters>>(plain), {.order = order});
      calls = 0;
      const std::string file = path("sortcheck-checkpoint-test.bin");
      const auto first = explore(counters, std::span<const Property<Counters>>(stopping),
                                 {.order = order, .checkpoint = file, .fingerprint = "toy"});
      clear_interrupt();
      ASSERT_EQ(first.verdict, Verdict::Incomplete);
      ASSERT_EQ(first.incomplete_reason, "interrupted");
      ASSERT_LT(first.stats.states, whole.stats.states);
      const auto resumed = explore(counters, std::span<const Property<Counters>>(plain),
                                   {.order = order, .resume = file, .fingerprint = "toy"});
      EXPECT_EQ(resumed.verdict, whole.verdict) << wrap;
      EXPECT_EQ(resumed.stats.states, whole.stats.states) << wrap;
      EXPECT_EQ(resumed.stats.transitions, whole.stats.transitions) << wrap;
      EXPECT_EQ(resumed.stats.depth, whole.stats.depth) << wrap;
      EXPECT_EQ(resumed.path, whole.path) << wrap;
      EXPECT_EQ(resumed.end_path, whole.end_path) << wrap;
      std::filesystem::remove(file);
    }
  }
}

TEST(Checkpoint, AnotherSearchsOrADamagedCheckpointIsRefused) {
  const Counters counters{.k = 2, .n = 30};
  calls = 0;
  const std::array stopping{Property<Counters>{"stop", "test", Expectation::Always, &stop_at_500}};
  const std::string file = path("sortcheck-checkpoint-other.bin");
  (void)explore(counters, std::span<const Property<Counters>>(stopping),
                {.checkpoint = file, .fingerprint = "mine"});
  clear_interrupt();
  const std::span<const Property<Counters>> none;
  EXPECT_THROW((void)explore(counters, none, {.resume = file, .fingerprint = "another"}),
               CheckpointError);
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  EXPECT_THROW((void)explore(counters, none, {.resume = file, .fingerprint = "mine"}),
               CheckpointError);
  std::ofstream(file) << "not a checkpoint";
  EXPECT_THROW((void)explore(counters, none, {.resume = file, .fingerprint = "mine"}),
               CheckpointError);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace sortcheck::checker
