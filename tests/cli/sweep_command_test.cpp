/// `sortcheck sweep`: a family's matrix, its exit status, the smallest failing scenario
/// written out and reproduced by `check`, and bad family files rejected with their line.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "binary.hpp"
#include "config/family.hpp"

namespace {

using nlohmann::json;
using sortcheck::cli::testing::data_file;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::read_text;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::signal_after;
using sortcheck::cli::testing::start;
using sortcheck::cli::testing::temp_dir;
using sortcheck::cli::testing::write_text;

[[nodiscard]] json cell(const json& matrix, const std::string& strategy,
                        const std::string& property) {
  for (const auto& c : matrix["cells"])
    if (c["strategy"] == strategy && c["property"] == property) return c;
  ADD_FAILURE() << "no cell " << strategy << " " << property;
  return {};
}

TEST(SweepCommand, MatrixCountsEveryScenarioAndWritesTheSmallestFailingOne) {
  const auto out = temp_dir() / "sweep-columns";
  const auto r =
      run({"sweep", data_file("columns-family.toml"), "--out", out.string(), "--json", "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;  // base deadlocks on two large objects found together.
  const json m = json::parse(r.out);
  // 3 free cells: 3 placements of one object x 2 values of n, 3 of two objects x 4.
  EXPECT_EQ(m["scenarios"], 18);
  EXPECT_EQ(m["cells"].size(), 4u);
  const json base = cell(m, "base", "deadlock");
  EXPECT_EQ(base["result"], "violated");
  EXPECT_EQ(base["scenarios"], 18);
  EXPECT_EQ(cell(m, "priority", "deadlock")["result"], "holds");
  // The written scenario reproduces the failure with `check`.
  const std::string file = base["smallest_failing"];
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const auto again =
      run({"check", file, "--strategy", "base", "--property", "deadlock", "--quiet"});
  EXPECT_EQ(again.exit, 1) << again.err;
}

TEST(SweepCommand, TheFourByTwoFamilyGivesThePinnedMatrix) {
#if defined(__SANITIZE_ADDRESS__)
  // 82,432 checks: 3 s in Release, over 10 min under the sanitizers, where the small family
  // above already runs the same code.
  GTEST_SKIP() << "Release only: the whole 4x2 family";
#endif
  const auto r = run({"sweep", example("families/quadrants-4x2.toml"), "--out",
                      (temp_dir() / "sweep-q").string(), "--json", "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["scenarios"], 2576);
  // docs/findings.md "Scenario family": failing scenarios per cell.
  EXPECT_EQ(cell(m, "base", "deadlock")["failing"], 426);
  EXPECT_EQ(cell(m, "detection", "stuck")["failing"], 0);
  EXPECT_EQ(cell(m, "detection", "termination")["failing"], 0);
  EXPECT_EQ(cell(m, "priority", "termination")["failing"], 0);
  EXPECT_EQ(cell(m, "feasible", "termination")["failing"], 0);
  EXPECT_EQ(cell(m, "feasible", "theorem2")["failing"], 0);
  EXPECT_EQ(cell(m, "priority", "deadlock")["failing"], 6);
  EXPECT_EQ(cell(m, "feasible", "deadlock")["failing"], 12);
  EXPECT_EQ(cell(m, "base", "lemma1")["failing"], 152);
  for (const char* s : {"base", "detection", "priority", "feasible"}) {
    EXPECT_EQ(cell(m, s, "safety")["result"], "holds") << s;
    EXPECT_EQ(cell(m, s, "fact1")["result"], "holds") << s;
  }
}

struct BadFamily {
  std::string name, text;
  int line;
};

void PrintTo(const BadFamily& b, std::ostream* os) { *os << b.name; }

class SweepBadFamily : public ::testing::TestWithParam<BadFamily> {};

TEST_P(SweepBadFamily, ExitsTwoNamingFileAndLine) {
  const auto file = temp_dir() / (GetParam().name + ".toml");
  write_text(file, GetParam().text);
  const auto r = run({"sweep", file.string(), "--quiet"});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find(fmt::format("{}:{}: ", file.string(), GetParam().line)), std::string::npos)
      << r.err;
}

/// The layout of columns-family.toml: 2 agents, a 2x2 area, 10 lines before its [family].
[[nodiscard]] std::string layout() {
  const std::string text = read_text(data_file("columns-family.toml"));
  return text.substr(0, text.find("[family]"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, SweepBadFamily,
    ::testing::Values(
        BadFamily{"NoFamilyTable", layout(), 1},
        BadFamily{
            "UnknownKey",
            layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\nto = [1, 0]\ncolour = 1\n",
            18},
        BadFamily{"MoreAgentsNeededThanThereAre",
                  layout() + "[family]\nobjects = [1]\nagents_needed = [1, 3]\nto = [1, 0]\n", 16},
        BadFamily{"UnknownStrategy",
                  layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\n"
                             "to = [1, 0]\nstrategies = [\"nearest\"]\n",
                  18},
        BadFamily{"ObjectsInTheScenarioPart", layout() + "[[object]]\nat = [0, 0]\nto = [1, 0]\n",
                  14},
        BadFamily{"ObjectsListedTwice",
                  layout() + "[family]\nobjects = [1, 1]\nagents_needed = [1, 2]\nto = [1, 0]\n",
                  15}),
    [](const auto& p) { return p.param.name; });

}  // namespace

namespace {

TEST(SweepCommand, AReadingsAxisSaysUnderWhichReadingsEachClaimHolds) {
  const auto family = temp_dir() / "readings-axis.toml";
  // The 4x2 family's layout, two objects needing 3 agents each, under two readings.
  std::string text = read_text(example("families/quadrants-4x2.toml"));
  text = text.substr(0, text.find("[family]")) + R"([family]
objects = [2]
agents_needed = [3, 3]
to = [0, 1]
strategies = ["priority"]
properties = ["stuck"]
variants = ["defaults", "priority-leave=finder-only"]
)";
  write_text(family, text);

  const auto out_dir = temp_dir() / "sweep-readings";
  const auto r = run({"sweep", family.string(), "--out", out_dir.string(), "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.out.find("- priority stuck: holds under defaults; violated under "
                       "priority-leave=finder-only\n"),
            std::string::npos)
      << r.out;
  // The smallest failing scenario keeps its reading: checked again, it fails the same way.
  const auto file = out_dir / "quadrants-4x2.priority.stuck.r2.toml";
  ASSERT_TRUE(std::filesystem::exists(file)) << r.out;
  const auto again = run({"check", file.string(), "--strategy", "priority", "--quiet"});
  EXPECT_EQ(again.exit, 1) << again.out;
  const auto json_run =
      run({"sweep", family.string(), "--out", out_dir.string(), "--quiet", "--json"});
  const json m = json::parse(json_run.out);
  EXPECT_EQ(m["cells"][1]["reading"], "priority-leave=finder-only");
  EXPECT_EQ(m["cells"][0]["failing"], 0);
  EXPECT_GT(m["cells"][1]["failing"], 0);
}

}  // namespace

// Issue 9 item 4: sweeps that sample, run on all cores, and take the family's values
// from the command line.
namespace {

using sortcheck::config::Family;

/// Object placements as (x, y, n_i) triples, for comparing scenarios.
[[nodiscard]] std::vector<std::array<int, 3>> placements(const sortcheck::model::Scenario& s) {
  std::vector<std::array<int, 3>> out;
  for (const auto& o : s.objects) out.push_back({o.at.x, o.at.y, o.agents});
  return out;
}

/// The matrix without its timing fields, which alone may differ between runs.
[[nodiscard]] json untimed(json m) {
  m.erase("seconds");
  for (auto& c : m["cells"]) c.erase("seconds");
  return m;
}

/// The text output without its timing: the header's "in 3s" and the seconds column.
[[nodiscard]] std::string untimed_text(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("family ")) line = line.substr(0, line.rfind(" in "));
    if (line.starts_with("| ") && !line.starts_with("| strategy")) {
      // | strategy | property | result | scenarios | failing | incomplete | states | seconds | ...
      std::size_t bar = 0;
      for (int i = 0; i < 7; ++i) bar = line.find('|', bar + 1);
      line.erase(bar, line.find('|', bar + 1) - bar);
    }
    out += line + "\n";
  }
  return out;
}

/// The 4x2 family's layout under a [family] table of `family`.
[[nodiscard]] std::string four_by_two(const std::string& family) {
  const std::string text = read_text(example("families/quadrants-4x2.toml"));
  return text.substr(0, text.find("[family]")) + "[family]\n" + family;
}

TEST(SweepSample, FamilySizeCountsWhatScenariosOfLists) {
  const Family f = sortcheck::config::load_family(example("families/quadrants-4x2.toml"));
  // 7 free cells: C(7,2) * 4^2 + C(7,3) * 4^3.
  EXPECT_EQ(sortcheck::config::family_size(f), 2576u);
  EXPECT_EQ(sortcheck::config::scenarios_of(f).size(), 2576u);
  // Past 2^64 - 1: none, "more than".
  const auto big = temp_dir() / "big-family.toml";
  write_text(big, R"(name = "big"
[area]
width = 1000
height = 1000
[[agent]]
subarea = [0, 0, 999, 999]
[family]
objects = [8]
agents_needed = [1, 1]
to = [0, 0]
)");
  EXPECT_EQ(sortcheck::config::family_size(sortcheck::config::load_family(big.string())),
            std::nullopt);
}

TEST(SweepSample, DrawsDistinctScenariosOfTheFamilySmallestFirst) {
  const Family f = sortcheck::config::load_family(example("families/quadrants-4x2.toml"));
  const auto all = sortcheck::config::scenarios_of(f);
  const auto sample = sortcheck::config::sample_of(f, 300, 7);
  ASSERT_EQ(sample.size(), 300u);
  std::size_t previous = 0;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    // Each is a scenario of the family, at a later place in its order than the one before
    // (so distinct, and smallest first), with the family's layout.
    const auto at =
        std::find_if(all.begin() + static_cast<long>(previous), all.end(),
                     [&](const auto& s) { return placements(s) == placements(sample[i]); });
    ASSERT_NE(at, all.end()) << "sampled scenario " << i << " out of order or not in the family";
    previous = static_cast<std::size_t>(at - all.begin()) + 1;
    EXPECT_EQ(sample[i].subareas, f.layout.subareas);
  }
  // Both object counts are drawn, in proportion: 336 of the 2576 scenarios have two objects.
  const auto two = std::count_if(sample.begin(), sample.end(),
                                 [](const auto& s) { return s.objects.size() == 2; });
  EXPECT_GT(two, 10);
  EXPECT_LT(two, 80);
}

TEST(SweepSample, TheSameSeedDrawsTheSameScenariosEverywhere) {
  const Family f = sortcheck::config::load_family(example("families/quadrants-4x2.toml"));
  const auto a = sortcheck::config::sample_of(f, 20, 42),
             b = sortcheck::config::sample_of(f, 20, 42);
  const auto c = sortcheck::config::sample_of(f, 20, 43);
  std::vector<std::vector<std::array<int, 3>>> pa, pb, pc;
  for (std::size_t i = 0; i < 20; ++i) {
    pa.push_back(placements(a[i]));
    pb.push_back(placements(b[i]));
    pc.push_back(placements(c[i]));
  }
  EXPECT_EQ(pa, pb);
  EXPECT_NE(pa, pc);
  // Pinned: checker::Random (std::mt19937_64 and its own mapping) gives these on every
  // standard library; a change here changes what every seed means.
  std::string drawn;
  for (const auto& s : sortcheck::config::sample_of(f, 3, 1)) {
    for (const auto& [x, y, n] : placements(s)) drawn += fmt::format("({},{})n{} ", x, y, n);
    drawn += "| ";
  }
  EXPECT_EQ(drawn,
            "(0,0)n4 (2,0)n2 (3,0)n1 | (0,0)n4 (3,0)n1 (1,1)n2 | (2,0)n2 (3,0)n2 (2,1)n3 | ");
}

TEST(SweepSample, ASampledSweepRepeatsAndIsTheSameOnAnyThreadCount) {
  const auto out = temp_dir() / "sweep-sampled";
  const std::vector<std::string> args{"sweep",      example("families/quadrants-4x2.toml"),
                                      "--sample",   "60",
                                      "--seed",     "7",
                                      "--strategy", "base,priority",
                                      "--property", "deadlock",
                                      "--property", "stuck",
                                      "--out",      out.string(),
                                      "--quiet"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> all = args;
    all.insert(all.end(), more.begin(), more.end());
    return run(all);
  };
  const auto file = out / "quadrants-4x2.base.deadlock.toml";
  const auto one = with({"--threads", "1", "--json"});
  ASSERT_EQ(one.exit, 1) << one.err;  // base deadlocks somewhere in this sample.
  const std::string written = read_text(file);
  const auto again = with({"--threads", "1", "--json"});
  const auto two = with({"--threads", "2", "--json"});
  EXPECT_EQ(again.exit, 1);
  EXPECT_EQ(two.exit, 1);
  EXPECT_EQ(untimed(json::parse(one.out)), untimed(json::parse(again.out)));
  EXPECT_EQ(untimed(json::parse(one.out)), untimed(json::parse(two.out)));
  EXPECT_EQ(read_text(file), written);  // The file --threads 2 wrote, the same.
  const auto text_one = with({"--threads", "1"}), text_two = with({"--threads", "2"});
  EXPECT_EQ(untimed_text(text_one.out), untimed_text(text_two.out));
  EXPECT_EQ(text_one.exit, text_two.exit);

  const json m = json::parse(one.out);
  EXPECT_EQ(m["sampled"], true);
  EXPECT_EQ(m["scenarios"], 60);
  EXPECT_EQ(m["sample"]["requested"], 60);
  EXPECT_EQ(m["sample"]["of"], 2576);
  EXPECT_EQ(m["sample"]["seed"], 7);
  EXPECT_EQ(m["cells"].size(), 4u);
  for (const auto& c : m["cells"]) EXPECT_EQ(c["scenarios"], 60) << c;
  EXPECT_NE(text_one.out.find("sampled: 60 of 2576 scenarios (seed 7); holds means none of "
                              "them fails, not that the family holds\n"),
            std::string::npos)
      << text_one.out;
  // Another seed, another sample.
  auto other = args;
  other[5] = "8";  // --seed 8
  other.push_back("--json");
  EXPECT_NE(untimed(json::parse(run(other).out)), untimed(json::parse(one.out)));
}

TEST(SweepSample, TheWholeFamilyOnAnyThreadCount) {
  const auto out = temp_dir() / "sweep-threads";
  auto sweep = [&](const char* threads) {
    return run({"sweep", data_file("columns-family.toml"), "--out", out.string(), "--json",
                "--quiet", "--threads", threads});
  };
  const auto one = sweep("1");
  const std::string written = read_text(out / "columns.base.deadlock.toml");
  const auto two = sweep("2"), all = sweep("0");
  EXPECT_EQ(one.exit, 1);
  EXPECT_EQ(two.exit, 1);
  EXPECT_EQ(untimed(json::parse(one.out)), untimed(json::parse(two.out)));
  EXPECT_EQ(untimed(json::parse(one.out)), untimed(json::parse(all.out)));
  EXPECT_EQ(json::parse(one.out)["sampled"], false);
  EXPECT_EQ(read_text(out / "columns.base.deadlock.toml"), written);
}

TEST(SweepSample, ASampleNotSmallerThanTheFamilyChecksAllOfIt) {
  // 18 scenarios (see the first test above).
  const auto r = run({"sweep", data_file("columns-family.toml"), "--sample", "18", "--out",
                      (temp_dir() / "sweep-fallback").string(), "--quiet"});
  EXPECT_EQ(r.exit, 1) << r.err;
  EXPECT_NE(r.out.find("family columns: 18 scenarios"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sample: 18 is not below the family's 18 scenarios, so all of them were "
                       "checked (seed 1 not used)\n"),
            std::string::npos)
      << r.out;
  const auto j = run({"sweep", data_file("columns-family.toml"), "--sample", "5000", "--out",
                      (temp_dir() / "sweep-fallback").string(), "--quiet", "--json"});
  const json m = json::parse(j.out);
  EXPECT_EQ(m["sampled"], false);
  EXPECT_EQ(m["scenarios"], 18);
  EXPECT_EQ(m["sample"]["requested"], 5000);
  EXPECT_EQ(m["sample"]["of"], 18);
  EXPECT_EQ(cell(m, "base", "deadlock")["scenarios"], 18);
}

TEST(SweepSample, ASampleFindsAViolationAndAHoldingSampleSaysItIsOnlyTheSample) {
  // 84 scenarios, 34 of them deadlock under base (two objects needing 3 or 4 agents each).
  const auto family = temp_dir() / "two-large.toml";
  write_text(family, four_by_two("objects = [2]\nagents_needed = [3, 4]\nto = [0, 1]\n"
                                 "strategies = [\"base\"]\nproperties = [\"deadlock\"]\n"));
  const auto out = temp_dir() / "sweep-two-large";
  const auto all = run({"sweep", family.string(), "--out", out.string(), "--quiet", "--json"});
  EXPECT_EQ(json::parse(all.out)["cells"][0]["failing"], 34);

  // Seed 4: 4 of the 5 sampled scenarios deadlock; the smallest is written and reproduces.
  const auto found = run({"sweep", family.string(), "--sample", "5", "--seed", "4", "--out",
                          out.string(), "--quiet", "--json"});
  ASSERT_EQ(found.exit, 1) << found.err;
  const json m = json::parse(found.out);
  EXPECT_EQ(m["result"], "violated");
  EXPECT_EQ(m["cells"][0]["failing"], 4);
  const std::string file = m["cells"][0]["smallest_failing"];
  EXPECT_NE(read_text(file).find("# The smallest sampled scenario of family"), std::string::npos);
  EXPECT_EQ(run({"check", file, "--strategy", "base", "--property", "deadlock", "--quiet"}).exit,
            1);

  // Seed 18: none of its 5 deadlocks, and the output does not claim the family.
  const auto lucky = run({"sweep", family.string(), "--sample", "5", "--seed", "18", "--out",
                          out.string(), "--quiet"});
  EXPECT_EQ(lucky.exit, 0) << lucky.err;
  EXPECT_NE(lucky.out.find("\nresult: holds on the 5 sampled scenarios only, not the family\n"),
            std::string::npos)
      << lucky.out;
  const json l = json::parse(run({"sweep", family.string(), "--sample", "5", "--seed", "18",
                                  "--out", out.string(), "--quiet", "--json"})
                                 .out);
  EXPECT_EQ(l["result"], "holds");
  EXPECT_EQ(l["sampled"], true);
  EXPECT_EQ(l["sample"]["holds_means"],
            "no counterexample among the 5 sampled scenarios, not that the family holds");

  // The same from the family file's own keys; the command line overrides them.
  const auto keyed = temp_dir() / "two-large-sampled.toml";
  write_text(keyed, read_text(family) + "sample = 5\nseed = 4\n");
  const auto from_file = run({"sweep", keyed.string(), "--out", out.string(), "--quiet", "--json"});
  EXPECT_EQ(untimed(json::parse(from_file.out)), untimed(m));
  const auto overridden =
      run({"sweep", keyed.string(), "--seed", "18", "--out", out.string(), "--quiet", "--json"});
  EXPECT_EQ(untimed(json::parse(overridden.out)), untimed(l));
}

TEST(SweepOverrides, TheCommandLineChoosesTheCells) {
  const auto out = temp_dir() / "sweep-overrides";
  const auto r = run({"sweep", example("families/quadrants-4x2.toml"), "--strategy", "base",
                      "--property", "deadlock", "--out", out.string(), "--quiet", "--json"});
  ASSERT_EQ(r.exit, 1) << r.err;
  const json m = json::parse(r.out);
  ASSERT_EQ(m["cells"].size(), 1u);
  EXPECT_EQ(m["cells"][0]["strategy"], "base");
  EXPECT_EQ(m["cells"][0]["property"], "deadlock");
  EXPECT_EQ(m["cells"][0]["failing"], 426);  // As the whole matrix's cell.
}

TEST(SweepOverrides, SemanticsLatencyAndBoundsTakeEffect) {
  const auto out = temp_dir() / "sweep-bounds";
  const std::string family = data_file("columns-family.toml");
  // Latency 2: the failing file's reproduction says so.
  const auto slow = run({"sweep", family, "--latency", "2", "--strategy", "base", "--property",
                         "deadlock", "--out", out.string(), "--quiet", "--json"});
  ASSERT_EQ(slow.exit, 1) << slow.err;
  EXPECT_NE(read_text(json::parse(slow.out)["cells"][0]["smallest_failing"].get<std::string>())
                .find("--latency 2"),
            std::string::npos);
  // Async: the written file's reproduction says so.
  const auto async = run({"sweep", family, "--semantics", "async", "--strategy", "base",
                          "--property", "deadlock", "--out", out.string(), "--quiet", "--json"});
  ASSERT_EQ(async.exit, 1) << async.err;
  EXPECT_NE(read_text(json::parse(async.out)["cells"][0]["smallest_failing"].get<std::string>())
                .find("--semantics async"),
            std::string::npos);
  // A bound every check reaches: each is incomplete, so is the sweep (exit 3).
  for (const std::vector<std::string>& bound :
       {std::vector<std::string>{"--max-states", "1"}, {"--time-limit", "0.000000001"}}) {
    std::vector<std::string> args{"sweep",  family,  "--strategy", "priority", "--property",
                                  "safety", "--out", out.string(), "--quiet",  "--json"};
    args.insert(args.end(), bound.begin(), bound.end());
    const auto r = run(args);
    EXPECT_EQ(r.exit, 3) << bound[0] << r.err;
    EXPECT_EQ(json::parse(r.out)["cells"][0]["incomplete"], 18) << bound[0];
  }
}

struct BadOverride {
  std::string name;
  std::vector<std::string> args;
  std::string message;
};

void PrintTo(const BadOverride& b, std::ostream* os) { *os << b.name; }

class SweepBadOverride : public ::testing::TestWithParam<BadOverride> {};

TEST_P(SweepBadOverride, ExitsTwoNamingTheOption) {
  std::vector<std::string> args{"sweep", data_file("columns-family.toml"), "--quiet", "--out",
                                (temp_dir() / "sweep-bad").string()};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const auto r = run(args);
  EXPECT_EQ(r.exit, 2) << r.out;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    Options, SweepBadOverride,
    ::testing::Values(BadOverride{"UnknownStrategy",
                                  {"--strategy", "base,nearest"},
                                  "--strategy: unknown strategy 'nearest'"},
                      BadOverride{"UnknownProperty",
                                  {"--property", "bogus"},
                                  "--property: unknown property 'bogus'"},
                      BadOverride{"UnknownSemantics", {"--semantics", "lockstep"}, "--semantics"},
                      BadOverride{"LatencyZero", {"--latency", "0"}, "--latency"},
                      BadOverride{"LatencyUnderAsync",
                                  {"--semantics", "async", "--latency", "2"},
                                  "--latency applies to --semantics sync only"},
                      BadOverride{"TimedClaimUnderAsync",
                                  {"--semantics", "async", "--property", "lemma1"},
                                  "--semantics: --property lemma1: read off the sync clock"},
                      BadOverride{"MaxStatesZero", {"--max-states", "0"}, "--max-states"},
                      BadOverride{"NegativeTimeLimit", {"--time-limit", "-1"}, "--time-limit"},
                      BadOverride{"SampleZero", {"--sample", "0"}, "--sample"},
                      BadOverride{"NegativeSeed", {"--sample", "3", "--seed", "-1"}, "--seed"},
                      BadOverride{"NegativeThreads", {"--threads", "-1"}, "--threads"},
                      // Once the pool's thread creation failed (std::system_error).
                      BadOverride{"ThreadsPastTheCap",
                                  {"--threads", "100000"},
                                  "--threads must be between 0 (every core) and 256"},
                      BadOverride{"SeedPastTwoToTheSixtyFour",
                                  {"--sample", "3", "--seed", "18446744073709551616"},
                                  "--seed"}),
    [](const auto& p) { return p.param.name; });

INSTANTIATE_TEST_SUITE_P(
    SampleKeys, SweepBadFamily,
    ::testing::Values(
        BadFamily{
            "SampleZero",
            layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\nto = [1, 0]\nsample = 0\n",
            18},
        BadFamily{
            "NegativeSeed",
            layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\nto = [1, 0]\nseed = -1\n",
            18},
        BadFamily{"TimeLimitNotANumber",
                  layout() + "[family]\nobjects = [1]\nagents_needed = [1, 2]\nto = [1, 0]\n"
                             "time_limit = \"long\"\n",
                  18}),
    [](const auto& p) { return p.param.name; });

}  // namespace

// Issue 11 item 2: families of any size, made scenario by scenario from their index.
namespace {

TEST(SweepFamily, ACountListedTwiceIsRejectedNamingItsLine) {
  const auto file = temp_dir() / "twice.toml";
  write_text(file,
             layout() + "[family]\nobjects = [2, 1, 2]\nagents_needed = [1, 2]\nto = [1, 0]\n");
  const auto r = run({"sweep", file.string(), "--quiet"});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_EQ(r.err, fmt::format("sortcheck: {}:15: family.objects lists 2 twice\n", file.string()));
  EXPECT_EQ(r.out, "");
}

/// A run of the binary with its peak resident set size, killed (SIGKILL, which no handler delays)
/// after `stop` if it has not ended by then.
struct Measured {
  int exit = -1;  ///< -1 if it did not exit normally (stopped).
  std::string out, err;
  long peak_mib = 0;
};

[[nodiscard]] Measured measured(const std::vector<std::string>& args,
                                std::optional<std::chrono::seconds> stop = std::nullopt) {
  const auto out = temp_dir() / "measured-stdout.txt", err = temp_dir() / "measured-stderr.txt";
  const int pid = start(args, out, err);
  if (stop) {
    std::this_thread::sleep_for(*stop);
    ::kill(pid, SIGKILL);  // Harmless if it has ended: not waited for, the pid is still its.
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  return {.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          .out = read_text(out),
          .err = read_text(err),
          .peak_mib = usage.ru_maxrss / 1024};  // Linux: KiB.
}

/// The 305 M family: 10x10, four agents, four objects each needing 1 to 3 of them, checked
/// under every strategy set for safety, deadlock and stuck (12 cells).
[[nodiscard]] std::string ten_by_ten() {
  return std::string(SORTCHECK_TEST_DATA_DIR) + "/quadrants-10x10.toml";
}

/// Listed, the family would take tens of gigabytes (before it was lazy, it died of
/// bad_alloc); a sweep of it takes a few megabytes. Sanitizers add their own.
#if defined(__SANITIZE_ADDRESS__)
constexpr long max_peak_mib = 1024;
#else
constexpr long max_peak_mib = 64;
#endif

TEST(SweepFamily, ASampleOfA305MillionFamilyRunsInBoundedMemory) {
  const auto out = temp_dir() / "sweep-ten-by-ten";
  const auto r = measured({"sweep", ten_by_ten(), "--sample", "5", "--out", out.string(), "--quiet",
                           "--json", "--threads", "2"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["sample"]["of"], 304'914'456);
  EXPECT_EQ(m["scenarios"], 5);
  EXPECT_EQ(m["cells"].size(), 12u);
  for (const auto& c : m["cells"]) EXPECT_EQ(c["scenarios"], 5) << c;
  EXPECT_LT(r.peak_mib, max_peak_mib);
  // max_states still applies per check: one state each, every check is incomplete.
  const auto bounded = measured({"sweep", ten_by_ten(), "--sample", "5", "--max-states", "1",
                                 "--out", out.string(), "--quiet", "--json"});
  ASSERT_EQ(bounded.exit, 3) << bounded.err;
  const json b = json::parse(bounded.out);
  for (const auto& c : b["cells"]) EXPECT_EQ(c["incomplete"], 5) << c;
}

TEST(SweepFamily, TheWhole305MillionFamilyStartsAndShowsProgressInBoundedMemory) {
  // Days of checks: stopped after a few seconds, by when the progress line has come.
  const auto r = measured(
      {"sweep", ten_by_ten(), "--out", (temp_dir() / "sweep-all").string(), "--threads", "2"},
      std::chrono::seconds(4));
  EXPECT_EQ(r.exit, -1) << r.err;  // Still running when stopped.
  EXPECT_NE(r.err.find("sweep: scenario "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/304914456, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/3658973472 checks (0%) on 2 threads"), std::string::npos) << r.err;
  EXPECT_LT(r.peak_mib, max_peak_mib);
}

TEST(SweepFamily, AFamilyPastTwoToTheSixtyFourSaysHowFarItsSweepGoes) {
  const auto family = temp_dir() / "past-64.toml";
  write_text(family, R"(name = "big"
[area]
width = 1000
height = 1000
[[agent]]
subarea = [0, 0, 999, 999]
[family]
objects = [8]
agents_needed = [1, 1]
to = [0, 0]
strategies = ["base"]
properties = ["safety"]
max_states = 100
)");
  const auto r = measured(
      {"sweep", family.string(), "--out", (temp_dir() / "sweep-64").string(), "--threads", "1"},
      std::chrono::seconds(2));
  EXPECT_TRUE(
      r.err.starts_with("note: the family has more than 18446744073709551615 scenarios; "
                        "this sweep checks the first 18446744073709551615\n"))
      << r.err;
  EXPECT_LT(r.peak_mib, max_peak_mib);
}

}  // namespace

namespace {

TEST(SweepFamily, AnInterruptPrintsThePartialMatrixAndExitsThree) {
  const auto out = temp_dir() / "interrupted-sweep.txt";
  const int status = signal_after(
      start({"sweep", ten_by_ten(), "--quiet", "--out", (temp_dir() / "interrupted-out").string()},
            out),
      SIGINT, 2000);
  const std::string matrix = read_text(out);
  // Base fails in the first scenarios already: violated (exit 1) with what was found.
  EXPECT_TRUE(status == 1 || status == 3) << status << matrix;
  EXPECT_NE(matrix.find("interrupted: "), std::string::npos) << matrix;
  EXPECT_NE(matrix.find("| base | safety |"), std::string::npos) << matrix;
}

}  // namespace
