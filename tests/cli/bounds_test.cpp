/// Hostile input and bounds (issue "never a wrong verdict, never a crash"): interrupts end a
/// run with its summary, a bound covers the whole command, the loader refuses what toml++
/// cannot take, and no scenario it accepts crashes a store.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "binary.hpp"

namespace {

using sortcheck::cli::testing::example;
using sortcheck::cli::testing::last_line_json;
using sortcheck::cli::testing::read_text;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::signal_after;
using sortcheck::cli::testing::start;
using sortcheck::cli::testing::temp_dir;
using sortcheck::cli::testing::untimed;
using sortcheck::cli::testing::write_text;

/// A search far longer than the test: priority on infeasible-4-4 under async, unreduced.
const std::vector<std::string> long_check = {"check",       example("infeasible-4-4.toml"),
                                             "--strategy",  "priority",
                                             "--semantics", "async",
                                             "--reduce",    "none",
                                             "--quiet"};

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, EndsTheSearchWithItsSummaryIncompleteAndExitThree) {
  const auto out = temp_dir() / fmt::format("interrupted-{}.txt", GetParam());
  EXPECT_EQ(signal_after(start(long_check, out), GetParam(), 1500), 3);
  const std::string summary = read_text(out);
  EXPECT_NE(summary.find("result: incomplete"), std::string::npos) << summary;
  EXPECT_NE(summary.find("bound: interrupted"), std::string::npos) << summary;
  EXPECT_NE(summary.find("states: "), std::string::npos) << summary;
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM));

TEST(Interrupt, EndsASimulationWithTheRunsDoneSoFar) {
  const auto out = temp_dir() / "simulate-interrupted.txt";
  const int pid = start({"simulate", example("random/figure2.toml"), "--runs", "1000", "--threads",
                         "1", "--quiet", "--out", (temp_dir() / "simulate-out").string()},
                        out);
  EXPECT_EQ(signal_after(pid, SIGINT, 1500), 3);
  const std::string summary = read_text(out);
  EXPECT_NE(summary.find("result: incomplete"), std::string::npos) << summary;
  EXPECT_NE(summary.find("bound: interrupted, "), std::string::npos) << summary;
}

TEST(Bounds, MaxStatesExploresExactlyThatMany) {
  for (const char* threads : {"1", "2"}) {
    const auto r =
        run({"check", example("paper-section4.toml"), "--semantics", "async", "--property",
             "safety", "--max-states", "1000", "--threads", threads, "--json", "--quiet"});
    ASSERT_EQ(r.exit, 3) << r.err;
    const auto j = last_line_json(r.out);
    EXPECT_EQ(j["states"], 1000) << threads;
    EXPECT_EQ(j["bound"], "max-states");
  }
}

TEST(Counters, TheDetectionLineGivesOneVerdictAtThirtyAndFortyThousandCells) {
  // Two agents halving a W x 1 line find objects (n = 2) at once; detection's timeout
  // 2(N-1)MTT passes 65,535 at W = 40000. A 16-bit wait counter wrapped there and made
  // `termination` find a cycle at depth 65,538: a wrong verdict.
  for (const int width : {30'000, 40'000}) {
    const int half = width / 2;
    const auto file = temp_dir() / fmt::format("detection-line-{}.toml", width);
    write_text(file, fmt::format(R"(name = "detection-line"
[area]
width = {0}
height = 1
[[agent]]
subarea = [0, 0, {1}, 0]
[[agent]]
subarea = [{2}, 0, {3}, 0]
[[object]]
at = [1, 0]
to = [0, 0]
agents = 2
[[object]]
at = [{4}, 0]
to = [0, 0]
agents = 2
)",
                                 width, half - 1, half, width - 1, half + 1));
    const auto r = run({"check", file.string(), "--strategy", "detection", "--property",
                        "termination", "--json", "--quiet"});
    ASSERT_EQ(r.exit, 0) << width << ": " << r.err;
    const auto j = last_line_json(r.out);
    EXPECT_EQ(j["result"], "holds") << width;
    // One run: the sweep to the object, the timeout, and the resolution, a state a step.
    EXPECT_EQ(j["states"], width * 9 / 2 + 9) << width;
  }
}

TEST(Bounds, ATimeLimitCoversTheWholeCommandNotJustTheSearch) {
  // A million-cell line: the search is quick, its shortest finishing run a million steps.
  const auto line = temp_dir() / "million-line.toml";
  write_text(line, R"(name = "million-line"
[area]
width = 1000000
height = 1
[[agent]]
subarea = [0, 0, 499999, 0]
[[agent]]
subarea = [500000, 0, 999999, 0]
[[object]]
at = [1, 0]
to = [0, 0]
agents = 1
)");
  const auto r = run(
      {"check", line.string(), "--time-limit", "1", "--memory-limit", "300", "--json", "--quiet"});
  ASSERT_TRUE(r.exit == 0 || r.exit == 3) << r.err;
  const auto j = last_line_json(r.out);
  // Whatever the search finished, nothing after it ran past the bounds: the summary's
  // seconds are the whole command's. The resident set is polled, so the memory bound may be
  // passed by what one poll's interval allocates.
  EXPECT_LT(j["seconds"].get<double>(), 1.5) << r.out;
  EXPECT_LT(j["peak_memory_mb"].get<double>(), 300.0 * 1.05) << r.out;
  if (r.exit == 0) {
    // On a fast machine the search ends early and building the run meets the memory bound
    // before the time limit: either bound, whichever comes first, stops it.
    EXPECT_TRUE(j["run_not_built"] == "time-limit" || j["run_not_built"] == "memory-limit")
        << r.out;
  }
}

/// A line of `n` one-cell subareas and one small object.
[[nodiscard]] std::string agents_line(int n) {
  std::string text = fmt::format("name = \"line-{}\"\n[area]\nwidth = {}\nheight = 1\n", n, n);
  for (int i = 0; i < n; ++i) text += fmt::format("[[agent]]\nsubarea = [{0}, 0, {0}, 0]\n", i);
  return text + "[[object]]\nat = [0, 0]\nto = [1, 0]\nagents = 1\n";
}

TEST(Bounds, TheLargestAgentCountTheLoaderAcceptsChecksOnEveryStore) {
  // 1000 agents: a state holds ~10^6 sub-fin messages, more than a store block.
  const auto file = temp_dir() / "thousand.toml";
  write_text(file, agents_line(1000));
  for (const char* threads : {"1", "2"}) {
    const auto r =
        run({"check", file.string(), "--max-states", "50", "--threads", threads, "--quiet"});
    EXPECT_TRUE(r.exit == 0 || r.exit == 3) << threads << ": " << r.err;
  }
}

/// Runs check on `text` as a scenario; expects exit 2 with `fragment` in the message.
void expect_refused(const std::string& name, const std::string& text, const std::string& fragment) {
  const auto file = temp_dir() / name;
  write_text(file, text);
  const auto r = run({"check", file.string(), "--quiet"});
  EXPECT_EQ(r.exit, 2) << name << ": " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << name << ": " << r.err;
}

TEST(Loader, RefusesWhatTomlPlusPlusCannotTakeBeforeItReadsIt) {
  std::string dotted = "a";
  for (int i = 0; i < 50'000; ++i) dotted += ".a";
  expect_refused("dotted.toml", dotted + " = 1\n", "dotted.toml:1: a dotted key of more than");
  expect_refused("arrays.toml", "x = " + std::string(50'000, '[') + "\n",
                 "arrays.toml:1: arrays and tables nested more than");
  expect_refused("tables.toml", "x = " + std::string(50'000, '{') + "\n", "nested more than");
  expect_refused("cyrillic.toml", "x = 1\xD0\xA2\n",
                 "cyrillic.toml:1: a non-ASCII character outside a string or a comment");
  expect_refused("big.toml", std::string(17 << 20, '#'), "files of at most");
  expect_refused("backslash.toml", "name = \"\"\"a\\\n  \xD0\xA2\"\"\"\n",
                 "backslash.toml:1: a non-ASCII character after a backslash");
  // A quote inside a bare value opens no string: toml++ reads on and asks about the `§`.
  expect_refused("quote-in-value.toml", "a=2\"\xC2\xA7\n",
                 "quote-in-value.toml:1: a quote where no key or value begins");
  expect_refused("quote-in-key.toml", "\n\nh'\xD2\x90' = 1\n",
                 "quote-in-key.toml:3: a quote where");
  // Only a pair's own `=` begins a value: after `1==` inside an array toml++ is in a bare
  // value still (found by the fuzzer: toml-unreachable-quote-after-bare-equals.toml).
  expect_refused("quote-after-equals.toml", "at = [2, 1==\"\xC3\xBA\"]\n",
                 "quote-after-equals.toml:1: a quote where no key or value begins");
  expect_refused("quote-after-value-equals.toml", "a = 1=\"\xC3\xBA\"\n",
                 "quote-after-value-equals.toml:1: a quote where no key or value begins");
  // Strings in multi-line arrays, arrays of inline tables, and headers are read as before.
  expect_refused("arrays-of-strings.toml",
                 "x = [\n  \"a\",\n  # c\n  \"b\",\n]\ny = [ { k = \"v\" }, \"w\", [ \"z\" ] ]\n"
                 "[[t]]\n\"q\" = 1\n",
                 "arrays-of-strings.toml:7: unknown key 't'");
  // Non-ASCII where TOML allows it is read as before, and quotes wherever keys and values begin.
  expect_refused("in-string.toml", "name = \"\xD0\xA2\" # \xD0\xA2\n", "needs 'area'");
  expect_refused("quotes.toml",
                 "\"name\" = 'a'\nx . \"y\" = [\"a\", 'b', \"\"\"c\"\"\"]\n"
                 "z = { \"k\" = \"v\", 'l' = '''w''' }\n[\"t\".'u']\n",
                 "quotes.toml:4: unknown key 't'");
}

TEST(Loader, ADeepTableInsideATraceIsRefusedToo) {
  const auto r0 = run({"check", example("paper-section4.toml"), "--trace-json",
                       (temp_dir() / "deep.trace.json").string(), "--quiet"});
  ASSERT_EQ(r0.exit, 1) << r0.err;
  auto trace = nlohmann::json::parse(read_text(temp_dir() / "deep.trace.json"));
  std::string dotted = "a";
  for (int i = 0; i < 50'000; ++i) dotted += ".a";
  trace["scenario"]["toml"] = dotted + " = 1\n";
  write_text(temp_dir() / "deep-edited.json", trace.dump());
  const auto r = run({"replay", (temp_dir() / "deep-edited.json").string()});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_NE(r.err.find("a dotted key of more than"), std::string::npos) << r.err;
}

}  // namespace

namespace {

TEST(Output, BadPathsAreRefusedBeforeTheSearchWithExitTwo) {
  const std::string scenario = example("paper-section4.toml");
  const std::string before = read_text(scenario);
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> cases{
      {{"--trace", scenario}, "--trace " + scenario + ": would overwrite the input file"},
      {{"--trace-json", "/nonexistent-dir/x.json"}, "no directory /nonexistent-dir"},
      {{"--graph", temp_dir().string()}, "is a directory"},
      {{"--msc", (temp_dir() / "same.svg").string(), "--html", (temp_dir() / "same.svg").string()},
       "named for two outputs"},
  };
  for (const Bad& b : cases) {
    std::vector<std::string> args{"check", scenario, "--quiet"};
    args.insert(args.end(), b.args.begin(), b.args.end());
    const auto r = run(args);
    EXPECT_EQ(r.exit, 2) << b.message;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("result:"), std::string::npos) << "searched first: " << r.out;
  }
  EXPECT_EQ(read_text(scenario), before);
}

/// Runs a shell command line; its exit status.
[[nodiscard]] int shell(const std::string& line) {
  const int status = std::system(line.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Output, AFailedWriteLeavesTheOldFileAndExitsTwo) {
  const auto trace = temp_dir() / "kept.json";
  const std::string check =
      fmt::format("'{}' check '{}' --quiet", SORTCHECK_BINARY, example("paper-section4.toml"));
  ASSERT_EQ(shell(fmt::format("{} --trace-json '{}' >/dev/null", check, trace.string())), 1);
  const std::string before = read_text(trace);
  // A 4 KiB file-size limit: the new trace cannot be written whole.
  EXPECT_EQ(shell(fmt::format("ulimit -f 4; {} --trace-json '{}' >/dev/null 2>&1", check,
                              trace.string())),
            2);
  EXPECT_EQ(read_text(trace), before);
  for (const auto& entry : std::filesystem::directory_iterator(temp_dir()))
    EXPECT_EQ(entry.path().filename().string().find(".kept.json."), std::string::npos)
        << "a temporary file was left: " << entry.path();
}

TEST(Output, AStandardOutputThatCannotBeWrittenExitsTwo) {
  EXPECT_EQ(shell(fmt::format("'{}' check '{}' --quiet >/dev/full 2>/dev/null", SORTCHECK_BINARY,
                              example("paper-section4.toml"))),
            2);
}

}  // namespace

namespace {

TEST(Checkpoint, ACheckStoppedByItsTimeLimitAndResumedEndsAsAnUninterruptedOne) {
  // 678,272 states to the counterexample, about 2 s: a half-second limit stops it midway.
  const std::vector<std::string> base{
      "check",  example("infeasible-4-4.toml"), "--semantics", "async", "--reduce", "none",
      "--quiet"};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = base;
    args.insert(args.end(), more.begin(), more.end());
    return run(args);
  };
  const auto whole = with({});
  ASSERT_EQ(whole.exit, 1) << whole.err;
  const std::string file = (temp_dir() / "check.checkpoint").string();
  const auto stopped = with({"--time-limit", "0.5", "--checkpoint", file});
  ASSERT_EQ(stopped.exit, 3) << stopped.err;
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto resumed = with({"--resume", file});
  EXPECT_EQ(resumed.exit, 1) << resumed.err;
  // The same trace and counts; only the timings differ.
  EXPECT_EQ(untimed(resumed.out), untimed(whole.out));
  // Another search's checkpoint is refused.
  const auto other = run({"check", example("infeasible-4-4.toml"), "--quiet", "--resume", file});
  EXPECT_EQ(other.exit, 2);
  EXPECT_NE(other.err.find("a checkpoint of another search"), std::string::npos) << other.err;
}

}  // namespace
