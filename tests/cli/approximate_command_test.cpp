/// `check --store hash-compaction|bitstate` and `--swarm` from the command line
/// (docs/approximate.md): exit 3 and the omission estimate when nothing is found, exit 1
/// and a trace that `replay` confirms when a violation is, exit 2 for what they cannot do.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "binary.hpp"

namespace {

using sortcheck::cli::testing::address_space_limits_apply;
using sortcheck::cli::testing::AddressSpaceLimit;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::last_line_json;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::temp_dir;

TEST(ApproximateCommand, RefusesWhatAnApproximateStoreCannotDo) {
  const std::string s = example("paper-section4.toml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--swarm", "2"}, "give --time-limit"},
      {{"--bits", "20"}, "--bits sizes the bitstate store"},
      {{"--store", "bitstate", "--property", "termination"}, "cannot check termination"},
      {{"--store", "hash-compaction", "--graph", (temp_dir() / "g.dot").string()},
       "does not take --graph"},
      {{"--store", "bitstate", "--checkpoint", (temp_dir() / "cp").string()},
       "does not take --checkpoint"},
      {{"--store", "bitstate", "--semantics", "async", "--audit"}, "does not take --audit"},
      {{"--swarm", "2", "--store", "hash-compaction", "--time-limit", "5"}, "bitstate workers"},
      {{"--store", "bitstate", "--bits", "5"}, "--bits"},
      {{"--store", "approximate"}, "--store"},
      {{"--swarm", "0", "--time-limit", "5"}, "--swarm"},
      {{"--store", "exact", "--swarm", "1", "--time-limit", "5"}, "bitstate workers"},
      {{"--store", "bitstate", "--memory-limit", "64"}, "needs 128 MiB, more than the"},
  };
  for (const auto& [extra, fragment] : cases) {
    std::vector<std::string> args = {"check", s, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run(args);
    EXPECT_EQ(r.exit, 2) << extra.front() << ": " << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << extra.front() << ": " << r.err;
  }
}

TEST(ApproximateCommand, LargeRequestsAreRefusedBeforeAnyAllocationOrThread) {
  if (!address_space_limits_apply) GTEST_SKIP() << "no address-space limit under ASan";
  // Under a 6 GB address space these once ended in std::bad_alloc or std::system_error:
  // exit 3 (memory) or 134 (std::terminate in a worker thread).
  const std::string s = example("paper-section4.toml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--store", "bitstate", "--bits", "36"},
       "--bits 36: the bit array of 2^36 bits needs 8.0 GiB, more than the"},
      {{"--swarm", "2", "--bits", "36", "--time-limit", "5"}, "need 24.0 GiB, more than the"},
      {{"--swarm", "256", "--time-limit", "5"}, "--bits 30 --swarm 256"},
      {{"--threads", "1000"}, "--threads"},
      {{"--threads", "4294967295"}, "--threads"},
  };
  const AddressSpaceLimit limit(6'000'000'000);
  for (const auto& [extra, fragment] : cases) {
    std::vector<std::string> args = {"check", s, "--semantics", "async", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run(args);
    EXPECT_EQ(r.exit, 2) << extra[1] << ": " << r.err << r.out;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << extra[1] << ": " << r.err;
  }
}

TEST(ApproximateCommand, FindingNothingIsIncompleteWithTheOmissionEstimateNeverHolds) {
  for (const char* store : {"hash-compaction", "bitstate"}) {
    const auto r =
        run({"check", example("small-objects.toml"), "--store", store, "--json", "--quiet"});
    ASSERT_EQ(r.exit, 3) << store << ": " << r.err;
    const auto j = last_line_json(r.out);
    EXPECT_EQ(j["result"], "incomplete");
    EXPECT_EQ(j["bound"], "approximate");
    EXPECT_EQ(j["approximate"], true);
    EXPECT_EQ(j["store"], store);
    EXPECT_EQ(j["states"], 11);  // As the exact search's, which holds.
    EXPECT_LT(j["expected_omitted"].get<double>(), 1e-12);
    EXPECT_LE(j["omission_probability"].get<double>(), j["expected_omitted"].get<double>());
    EXPECT_EQ(j.contains("bitstate"), std::string(store) == "bitstate");
  }
  const auto text = run({"check", example("small-objects.toml"), "--store", "bitstate"});
  EXPECT_NE(text.out.find("bound: approximate (the search found nothing, but its store may have "
                          "missed states: no verdict)"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.err.find("note: --store bitstate searches depth first"), std::string::npos);
}

TEST(ApproximateCommand, AViolationFoundIsReplayedAndItsTraceReplays) {
  const struct {
    std::vector<std::string> options;
    const char* name;
  } cases[] = {
      {{"--store", "hash-compaction"}, "hc"},
      {{"--store", "bitstate", "--bits", "24"}, "bitstate"},
      {{"--semantics", "async", "--swarm", "2", "--bits", "24", "--time-limit", "120"}, "swarm"},
  };
  for (const auto& c : cases) {
    const auto trace = (temp_dir() / (std::string(c.name) + ".trace.json")).string();
    std::vector<std::string> args = {
        "check", example("paper-section4.toml"), "--json", "--quiet", "--trace-json", trace};
    args.insert(args.end(), c.options.begin(), c.options.end());
    const auto r = run(args);
    ASSERT_EQ(r.exit, 1) << c.name << ": " << r.err;
    const auto j = last_line_json(r.out);
    EXPECT_EQ(j["result"], "violated") << c.name;
    EXPECT_EQ(j["property"], "stuck") << c.name;
    EXPECT_EQ(j["approximate"], true) << c.name;
    if (std::string(c.name) == "swarm") {
      EXPECT_EQ(j["swarm"]["workers"], 2);
    }
    const auto replayed = run({"replay", trace});
    EXPECT_EQ(replayed.exit, 0) << c.name << ": " << replayed.err << replayed.out;
  }
}

}  // namespace
