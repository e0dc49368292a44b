/// `sortcheck check` through the binary: invalid scenarios and bad usage exit 2, verdicts
/// exit 0, 1 and 3 (cli.md "Exit status"), and the summary's JSON form.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "binary.hpp"
#include "checker/explorer.hpp"
#include "cli/commands.hpp"
#include "properties/catalogue.hpp"

namespace {

using sortcheck::cli::testing::data_file;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::last_line_json;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::temp_dir;

[[nodiscard]] bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

/// "a-b.toml" -> "a_b": a GoogleTest parameter name.
[[nodiscard]] std::string test_name(std::string s) {
  s = s.substr(0, s.find('.'));
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

struct BadFile {
  std::string file;
  int line;
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.file; }

class CheckBadScenario : public ::testing::TestWithParam<BadFile> {};

TEST_P(CheckBadScenario, ExitsTwoNamingFileAndLine) {
  const std::string path = data_file(GetParam().file);
  const auto r = run({"check", path, "--quiet"});
  EXPECT_EQ(r.exit, 2) << r.err;
  EXPECT_TRUE(contains(r.err, fmt::format("{}:{}: ", path, GetParam().line))) << r.err;
  EXPECT_FALSE(contains(r.out, "result:")) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    DataFiles, CheckBadScenario,
    ::testing::Values(BadFile{"unknown-agent-key.toml", 9}, BadFile{"overlapping-subareas.toml", 9},
                      BadFile{"object-outside.toml", 11}, BadFile{"syntax-error.toml", 5},
                      BadFile{"too-few-agents.toml", 12}, BadFile{"two-objects-one-cell.toml", 14}),
    [](const auto& p) { return test_name(p.param.file); });

TEST(CheckCommand, NonexistentScenarioExitsTwo) {
  const std::string path = (temp_dir() / "no-such-file.toml").string();
  const auto r = run({"check", path, "--quiet"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_TRUE(contains(r.err, path)) << r.err;
}

TEST(CheckCommand, DirectoryAsScenarioExitsTwo) {
  const auto r = run({"check", temp_dir().string(), "--quiet"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_TRUE(contains(r.err, temp_dir().string())) << r.err;
}

struct Usage {
  std::string name;
  std::vector<std::string> options;
};

void PrintTo(const Usage& u, std::ostream* os) { *os << u.name; }

class CheckUsageError : public ::testing::TestWithParam<Usage> {};

TEST_P(CheckUsageError, ExitsTwoWithoutAVerdict) {
  std::vector<std::string> args{"check", example("single-large.toml"), "--quiet"};
  args.insert(args.end(), GetParam().options.begin(), GetParam().options.end());
  const auto r = run(args);
  EXPECT_EQ(r.exit, 2) << r.out << r.err;
  EXPECT_FALSE(contains(r.out, "result:")) << r.out;
  EXPECT_TRUE(contains(r.err, "sortcheck: ")) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Options, CheckUsageError,
    ::testing::Values(Usage{"UnknownStrategy", {"--strategy", "nope"}},
                      Usage{"UnknownSemantics", {"--semantics", "parallel"}},
                      Usage{"UnknownProperty", {"--property", "liveness"}},
                      Usage{"PropertyNotInContract", {"--property", "theorem3"}},
                      Usage{"EmptyPropertyName", {"--property", "safety,,deadlock"}},
                      Usage{"ZeroLatency", {"--latency", "0"}},
                      Usage{"LatencyUnderAsync", {"--semantics", "async", "--latency", "2"}},
                      Usage{"UnknownSearch", {"--search", "xyz"}},
                      Usage{"UnknownOption", {"--frobnicate"}},
                      Usage{"NonNumericMaxStates", {"--max-states", "many"}},
                      // A bound that means nothing is refused, never read as "none".
                      Usage{"NegativeTimeLimit", {"--time-limit", "-1"}},
                      Usage{"NaNTimeLimit", {"--time-limit", "nan"}},
                      Usage{"InfiniteTimeLimit", {"--time-limit", "inf"}},
                      Usage{"ZeroTimeLimit", {"--time-limit", "0"}},
                      Usage{"NegativeMaxStates", {"--max-states", "-1"}},
                      Usage{"ZeroMaxStates", {"--max-states", "0"}},
                      Usage{"NegativeMemoryLimit", {"--memory-limit", "-5"}},
                      Usage{"OverflowingMemoryLimit", {"--memory-limit", "17592186044416"}},
                      Usage{"NegativeInboxCapacity", {"--inbox-capacity", "-1"}},
                      Usage{"NegativeThreads", {"--threads", "-1"}}),
    [](const auto& p) { return p.param.name; });

TEST(CheckCommand, SingleLargeHoldsWithExitZero) {
  const auto r = run({"check", example("single-large.toml"), "--quiet"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "result: holds\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "property: -\n")) << r.out;
}

TEST(CheckCommand, PaperSection4DeadlocksWithExitOne) {
  // The default properties are safety,stuck: base's §4 deadlock is permanent.
  const auto r = run({"check", example("paper-section4.toml"), "--quiet"});
  EXPECT_EQ(r.exit, 1) << r.err;
  EXPECT_TRUE(contains(r.out, "result: violated\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "property: stuck\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "checked: safety,stuck\n")) << r.out;
  // The paper's configuration on request, said to be permanent.
  const auto d =
      run({"check", example("paper-section4.toml"), "--property", "deadlock", "--quiet"});
  EXPECT_EQ(d.exit, 1) << d.err;
  EXPECT_TRUE(contains(d.out, "the deadlock is permanent: no agent can act (stuck)\n")) << d.out;
}

TEST(CheckCommand, DetectionReachesThePapersDeadlockAndMovesOn) {
  // Under detection the configuration is reached by design and broken: the default check
  // passes, and `deadlock` says which agent acts next, by which rule.
  for (const auto& file : sortcheck::cli::testing::example_files()) {
    const auto r = run({"check", file.string(), "--strategy", "detection", "--quiet"});
    EXPECT_EQ(r.exit, 0) << file << r.out << r.err;
  }
  const auto d = run({"check", example("paper-section4.toml"), "--strategy", "detection",
                      "--property", "deadlock", "--quiet"});
  EXPECT_EQ(d.exit, 1) << d.err;
  EXPECT_TRUE(contains(d.out, "the deadlock is transient")) << d.out;
  EXPECT_TRUE(contains(d.out, "r1 communication: detection: waited 5 of 24 time units")) << d.out;
}

TEST(CheckCommand, MaxStatesBoundGivesIncompleteWithExitThree) {
  const auto r = run({"check", example("single-large.toml"), "--semantics", "async", "--max-states",
                      "100", "--quiet"});
  EXPECT_EQ(r.exit, 3) << r.err;
  EXPECT_TRUE(contains(r.out, "result: incomplete\n")) << r.out;
}


TEST(CheckCommand, JsonSummaryIsOneObjectOnTheLastLine) {
  const auto r = run({"check", example("paper-section4.toml"), "--json", "--quiet"});
  EXPECT_EQ(r.exit, 1) << r.err;
  const auto summary = last_line_json(r.out);
  ASSERT_TRUE(summary.is_object()) << r.out;
  for (const char* key : {"result", "property", "strategy", "semantics", "states", "transitions",
                          "depth", "seconds", "states_per_second", "peak_memory_mb"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["result"], "violated");
  EXPECT_EQ(summary["property"], "stuck");
  EXPECT_EQ(summary["strategy"], "base");
  EXPECT_EQ(summary["semantics"], "sync");
  EXPECT_GT(summary["states"].get<long>(), 0);
}

TEST(CheckCommand, JsonSummaryOfAHoldingCheckHasANullProperty) {
  const auto r = run({"check", example("single-large.toml"), "--json", "--quiet"});
  EXPECT_EQ(r.exit, 0) << r.err;
  const auto summary = last_line_json(r.out);
  EXPECT_EQ(summary["result"], "holds");
  EXPECT_TRUE(summary["property"].is_null());
}

TEST(CheckCommand, EveryStrategySetIsSelectable) {
  for (const char* s : {"base", "detection", "priority", "feasible"}) {
    const auto r =
        run({"check", example("single-large.toml"), "--strategy", s, "--json", "--quiet"});
    EXPECT_EQ(r.exit, 0) << s << r.err;
    EXPECT_EQ(last_line_json(r.out)["strategy"], s);
  }
}

TEST(CheckCommand, AMistypedCommandOrOptionGetsTheNearestNameAndItsHelp) {
  const auto command = run({"chek", example("single-large.toml")});
  EXPECT_EQ(command.exit, 2);
  EXPECT_TRUE(contains(command.err, "unknown command 'chek'; did you mean 'check'?"))
      << command.err;
  const auto option = run({"check", example("single-large.toml"), "--semantic", "async"});
  EXPECT_EQ(option.exit, 2);
  EXPECT_TRUE(contains(option.err, "did you mean '--semantics'?")) << option.err;
  EXPECT_TRUE(contains(option.err, "run 'sortcheck check --help'")) << option.err;
  const auto equals = run({"sweep", "f.toml", "--time-limt=3"});
  EXPECT_TRUE(contains(equals.err, "did you mean '--time-limit'?")) << equals.err;
  // Nothing near: no guess.
  const auto far = run({"check", example("single-large.toml"), "--frobnicate"});
  EXPECT_FALSE(contains(far.err, "did you mean")) << far.err;
}

TEST(CheckCommand, UnknownStrategyExitsTwoListingTheSets) {
  const auto r = run({"check", example("single-large.toml"), "--strategy", "nearest", "--quiet"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_TRUE(contains(r.err, "nearest not in {all,base,detection,priority,feasible}")) << r.err;
}

TEST(CheckCommand, DetectionModeIsForTheDetectionSetOnly) {
  const auto probe =
      run({"check", example("paper-section4.toml"), "--strategy", "detection", "--detection",
           "probe", "--property", "safety,stuck", "--json", "--quiet"});
  EXPECT_EQ(probe.exit, 0) << probe.err;
  EXPECT_EQ(last_line_json(probe.out)["detection"], "probe");
  const auto other = run({"check", example("paper-section4.toml"), "--strategy", "priority",
                          "--detection", "probe", "--quiet"});
  EXPECT_EQ(other.exit, 2);
  EXPECT_TRUE(contains(other.err, "--detection applies to --strategy detection only")) << other.err;
  const auto bad = run({"check", example("paper-section4.toml"), "--strategy", "detection",
                        "--detection", "sometimes", "--quiet"});
  EXPECT_EQ(bad.exit, 2);
}

TEST(CheckCommand, MessagesAreCountedByKindAlongTheReportedRun) {
  const auto deadlock = run({"check", example("paper-section4.toml"), "--json", "--quiet"});
  const auto counted = last_line_json(deadlock.out)["messages"];
  EXPECT_EQ(counted["run"], "counterexample");
  EXPECT_EQ(counted["help"], 6);  // Two finders broadcast to three agents each.
  EXPECT_EQ(counted["will-help"], 2);
  EXPECT_EQ(counted["reject"], 0);
  EXPECT_TRUE(contains(deadlock.out, "messages sent: help 6, will-help 2")) << deadlock.out;
  const auto holds =
      run({"check", example("paper-section4.toml"), "--strategy", "priority", "--json", "--quiet"});
  EXPECT_EQ(last_line_json(holds.out)["messages"]["run"], "shortest finishing run");
}

TEST(CheckCommand, WitnessPrintsAShortestFinishingRun) {
  const auto r = run(
      {"check", example("paper-section4.toml"), "--strategy", "feasible", "--witness", "--quiet"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "shortest run to the finished task")) << r.out;
  EXPECT_TRUE(contains(r.out, ": task finished")) << r.out;
}

TEST(CheckCommand, GraphWritesTheExploredSpaceAsDotWhenSmall) {
  const auto file = temp_dir() / "p4.dot";
  const auto r =
      run({"check", example("paper-section4.toml"), "--graph", file.string(), "--quiet"});
  EXPECT_EQ(r.exit, 1) << r.err;
  const std::string dot = sortcheck::cli::testing::read_text(file);
  EXPECT_TRUE(contains(dot, "digraph")) << dot;
  EXPECT_TRUE(contains(dot, "6[label=")) << dot;  // The 7 states of the §4 run, 0..6.
  EXPECT_FALSE(contains(dot, "7[label=")) << dot;
  EXPECT_TRUE(contains(dot, "color=red")) << dot;                      // The counterexample.
  EXPECT_TRUE(contains(dot, "->1 [label=\"tick\",color=red")) << dot;  // Arcs name their action.
  EXPECT_TRUE(contains(dot, "in flight: help(o1) r1->r2")) << dot;     // Nodes, their messages.
  // Too large to draw: the run found (here a shortest finishing run) and its neighbours.
  const auto big = temp_dir() / "big.dot";
  const auto async = run({"check", example("single-large.toml"), "--semantics", "async", "--reduce",
                          "none", "--graph", big.string(), "--quiet"});
  EXPECT_EQ(async.exit, 0) << async.err;
  EXPECT_TRUE(contains(async.err, "the shortest finishing run and the states one action from it"))
      << async.err;
  const std::string path = sortcheck::cli::testing::read_text(big);
  EXPECT_TRUE(contains(path, "color=red"));
  EXPECT_TRUE(contains(path, "color=gray"));
  EXPECT_TRUE(contains(path, "[label=\"step r1\""));
}

TEST(CheckCommand, ReductionIsNamedRefusedWhereItCannotHoldAndAudited) {
  // Async: por by default, named in the summary; --audit agrees with the unreduced search.
  const auto por = run({"check", example("single-large.toml"), "--semantics", "async", "--audit",
                        "--json", "--quiet"});
  EXPECT_EQ(por.exit, 0) << por.err;
  EXPECT_TRUE(contains(por.out, R"("reduction":"por")")) << por.out;
  EXPECT_TRUE(contains(por.out, R"("result":"agrees")")) << por.out;
  const auto none = run({"check", example("single-large.toml"), "--semantics", "async", "--reduce",
                         "none", "--quiet"});
  EXPECT_TRUE(contains(none.out, "reduction: none")) << none.out;
  // Sync has nothing to reduce; timed claims are not preserved: both refused, exit 2.
  const auto sync = run({"check", example("paper-section4.toml"), "--reduce", "por", "--quiet"});
  EXPECT_EQ(sync.exit, 2);
  EXPECT_TRUE(contains(sync.err, "async only")) << sync.err;
  const auto timed = run({"check", example("paper-section4.toml"), "--semantics", "async",
                          "--property", "theorem1", "--reduce", "por", "--quiet"});
  EXPECT_EQ(timed.exit, 2);
  EXPECT_TRUE(contains(timed.err, "does not preserve")) << timed.err;
  const auto timed_default = run({"check", example("paper-section4.toml"), "--semantics", "async",
                                  "--property", "theorem1", "--quiet", "--max-states", "1000"});
  EXPECT_TRUE(contains(timed_default.out, "reduction: none")) << timed_default.out;
  const auto bad = run({"check", example("paper-section4.toml"), "--reduce", "some"});
  EXPECT_EQ(bad.exit, 2);
}

TEST(CheckCommand, ThreadsAreReportedAndGiveTheSameCounts) {
  for (const char* reduce : {"none", "por"}) {
    const auto one = run({"check", example("single-large.toml"), "--semantics", "async", "--reduce",
                          reduce, "--threads", "1", "--json", "--quiet"});
    const auto two = run({"check", example("single-large.toml"), "--semantics", "async", "--reduce",
                          reduce, "--threads", "2", "--json", "--quiet"});
    EXPECT_EQ(one.exit, 0) << one.err;
    EXPECT_EQ(two.exit, 0) << two.err;
    EXPECT_EQ(last_line_json(one.out)["threads"], 1);
    EXPECT_EQ(last_line_json(two.out)["threads"], 2);
    EXPECT_EQ(last_line_json(one.out)["states"], last_line_json(two.out)["states"]) << reduce;
  }
  const auto text = run({"check", example("small-objects.toml"), "--threads", "2", "--quiet"});
  EXPECT_TRUE(contains(text.out, "threads: 2\n")) << text.out;
  // A counterexample of the parallel search replays (check validates it before printing).
  const auto deadlock = run({"check", example("paper-section4.toml"), "--threads", "2", "--quiet"});
  EXPECT_EQ(deadlock.exit, 1) << deadlock.err;
  EXPECT_TRUE(contains(deadlock.out, "replay: ok")) << deadlock.out;
  // DFS explores on one thread, and says so when more were asked.
  const auto dfs = run({"check", example("small-objects.toml"), "--search", "dfs", "--threads", "2",
                        "--json", "--quiet"});
  EXPECT_EQ(last_line_json(dfs.out)["threads"], 1);
  EXPECT_TRUE(contains(dfs.err, "one thread")) << dfs.err;
}

TEST(CheckCommand, WithTwoThreadsADepthFirstWorkerRacesTheBreadthFirstSearch) {
  // Five agents, two objects of n = 4: a breadth-first search finds no deadlock in 300 s
  // (depth 18 at 60 s), a depth-first one finds one in under a second (checker/race.hpp).
  const std::string file = std::string(SORTCHECK_TEST_DATA_DIR) + "/five-agents-two-large.toml";
  const auto json = temp_dir() / "raced.json";
  // The worker gets as long as it needs (under the sanitizers on a loaded machine the
  // default 10 s window was once too short, and the breadth-first search then runs on
  // without end); the time limit bounds a failure.
  const auto r = run({"check", file, "--semantics", "async", "--threads", "2", "--race", "600",
                      "--time-limit", "900", "--trace-json", json.string(), "--json", "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  const auto summary = last_line_json(r.out);
  EXPECT_EQ(summary["result"], "violated");
  EXPECT_EQ(summary["race"]["found_by"], "dfs") << summary.dump();
  EXPECT_EQ(summary["race"]["shortest"], false);
  EXPECT_TRUE(contains(r.out, "not known to be the shortest")) << r.out;
  EXPECT_TRUE(contains(r.out, "replay: ok")) << r.out;  // Validated before it was printed.
  const auto replayed = run({"replay", json.string()});
  EXPECT_EQ(replayed.exit, 0) << replayed.err;
  // --race 0, or one thread: no race, and no race line.
  const auto plain = run({"check", example("paper-section4.toml"), "--threads", "2", "--race", "0",
                          "--json", "--quiet"});
  EXPECT_FALSE(last_line_json(plain.out).contains("race")) << plain.out;
  const auto shortest =
      run({"check", example("paper-section4.toml"), "--threads", "2", "--json", "--quiet"});
  EXPECT_EQ(last_line_json(shortest.out)["race"]["found_by"], "bfs") << shortest.out;
  EXPECT_EQ(last_line_json(shortest.out)["race"]["shortest"], true);
}

TEST(CheckCommand, MemoryLimitHoldsInTheTerminationPhase) {
  // The search itself fits in 40 MB (about 24 MB); with the graph analysis on top it would
  // not (about 30 MB peak unbounded, estimated higher): the whole space is explored, then
  // the run stops before the analysis, incomplete, never holds.
  const auto r =
      run({"check", example("single-large.toml"), "--semantics", "async", "--strategy", "detection",
           "--property", "termination", "--memory-limit", "40", "--json", "--quiet"});
  EXPECT_EQ(r.exit, 3) << r.out << r.err;
  const auto j = last_line_json(r.out);
  EXPECT_EQ(j["bound"], "memory-limit");
#ifdef NDEBUG  // Sanitizer builds add shadow memory the limit is checked against late.
  EXPECT_EQ(j["states"], 240143);  // The search was complete.
  EXPECT_LT(j["peak_memory_mb"].get<double>(), 40.0);
#endif
}

}  // namespace

namespace {

TEST(CheckCommand, VariantsAreListedAndNamedInTheSummary) {
  const auto list = run({"variants"});
  EXPECT_EQ(list.exit, 0);
  for (const char* key : {"detection", "recovery", "priority-leave", "stale-help", "leave",
                          "module-order", "feasible-l", "sorted-sequence", "travel-slack"})
    EXPECT_TRUE(contains(list.out, std::string(key) + ": ")) << key;
  const auto plain = run({"check", example("paper-section4.toml"), "--quiet"});
  EXPECT_TRUE(contains(plain.out, "readings: defaults\n")) << plain.out;
  const auto r = run({"check", example("paper-section4.toml"), "--strategy", "priority",
                      "--variant", "priority-leave=finder-only", "--variant", "travel-slack=1",
                      "--property", "safety,stuck", "--quiet", "--json"});
  EXPECT_EQ(r.exit, 0) << r.err;
  const auto j = last_line_json(r.out);
  EXPECT_EQ(j["readings"]["priority-leave"], "finder-only");
  EXPECT_EQ(j["readings"]["travel-slack"], "1");
  EXPECT_EQ(j["readings"]["stale-help"], "keep");
}

TEST(CheckCommand, BadVariantsExitTwoNamingThem) {
  const auto key =
      run({"check", example("paper-section4.toml"), "--variant", "colour=red", "--quiet"});
  EXPECT_EQ(key.exit, 2);
  EXPECT_TRUE(contains(key.err, "unknown variant 'colour'")) << key.err;
  const auto value =
      run({"check", example("paper-section4.toml"), "--variant", "stale-help=never", "--quiet"});
  EXPECT_EQ(value.exit, 2);
  EXPECT_TRUE(contains(value.err, "unknown value 'never' (expected keep|expire|sub-fin)")) << value.err;
  const auto shape =
      run({"check", example("paper-section4.toml"), "--variant", "stale-help", "--quiet"});
  EXPECT_EQ(shape.exit, 2);
  EXPECT_TRUE(contains(shape.err, "expected KEY=VALUE")) << shape.err;
  const auto async = run({"check", example("paper-section4.toml"), "--semantics", "async",
                          "--variant", "travel-slack=1", "--quiet"});
  EXPECT_EQ(async.exit, 2);
  EXPECT_TRUE(contains(async.err, "travel-slack applies to --semantics sync")) << async.err;
}

}  // namespace

TEST(CheckCommand, StrategyAllSharesOneTimeLimitAmongTheSetsAndNamesEachOnItsProgress) {
  const auto r = run({"check", example("feasible-3-2.toml"), "--strategy", "all", "--semantics",
                      "async", "--time-limit", "6", "--json"});
  EXPECT_EQ(r.exit, 3) << r.err;
  const auto j =
      nlohmann::json::parse(r.out.substr(r.out.rfind('{', r.out.find("\"comparison\""))));
  double seconds = 0;
  for (const auto& row : j["comparison"]) {
    EXPECT_EQ(row["result"], "incomplete") << row;
    EXPECT_GT(row["states"].get<std::uint64_t>(), 1u) << row;  // Each set had its share.
    seconds += row["seconds"].get<double>();
  }
  EXPECT_LT(seconds, 6.5) << j;  // The limit is the command's, not each set's.
  EXPECT_TRUE(contains(r.err, "progress [base]: ")) << r.err;
}

TEST(CheckCommand, IncompleteSaysHowFarItGotAndWhatToTry) {
  const auto r = run({"check", example("paper-section4.toml"), "--semantics", "async",
                      "--max-states", "100", "--quiet"});
  EXPECT_EQ(r.exit, 3);
  EXPECT_TRUE(contains(r.out, "reached: 100 states, depth ")) << r.out;
  EXPECT_TRUE(contains(r.out, "to go further, try a larger --max-states, --threads 2")) << r.out;
}

TEST(Figure1Command, DrawsTheStatesTheModelEntersAndRefusesASpaceTooLargeToExplore) {
  const auto r = run({"figure1", example("single-large.toml"), "--strategy", "base"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "\"SEARCHING\" -> \"WAITING\" [label=\"search / help\"]")) << r.out;
  EXPECT_TRUE(contains(r.out, "\"S-REPLY\" -> \"HELPING\" [label=\"accept\"]")) << r.out;
  EXPECT_FALSE(contains(r.out, "R-REPLY")) << r.out;  // base never leaves a group.
  const auto big = run(
      {"figure1", example("paper-section4.toml"), "--semantics", "async", "--max-states", "1000"});
  EXPECT_EQ(big.exit, 2);
  EXPECT_TRUE(contains(big.err, "more than 1000 states")) << big.err;
}

TEST(CheckCommand, StrategyAllComparesEverySetInOneTable) {
  const auto r = run({"check", example("paper-section4.toml"), "--strategy", "all", "--quiet"});
  EXPECT_EQ(r.exit, 1) << r.err;  // base deadlocks (Lin & Hsu §4).
  EXPECT_TRUE(
      contains(r.out, "| strategy | result | property | states | transitions | run | steps |"));
  EXPECT_TRUE(contains(r.out, "| base | violated | stuck | 7 | 7 | counterexample | 6 |")) << r.out;
  EXPECT_TRUE(contains(r.out, "| priority | holds | - | 32 | 33 | shortest finishing run | 20 |"));
  EXPECT_TRUE(contains(r.out, "\nresult: violated\n"));
  const auto j =
      run({"check", example("paper-section4.toml"), "--strategy", "all", "--json", "--quiet"});
  const auto summary = nlohmann::json::parse(j.out);
  ASSERT_EQ(summary["comparison"].size(), 4u);
  EXPECT_EQ(summary["comparison"][3]["strategy"], "feasible");
  EXPECT_EQ(summary["result"], "violated");
  // A single-scenario comparison that holds everywhere exits 0.
  EXPECT_EQ(run({"check", example("single-large.toml"), "--strategy", "all", "--quiet"}).exit, 0);
  // One table has no single trace.
  const auto traced = run({"check", example("paper-section4.toml"), "--strategy", "all", "--trace",
                           (temp_dir() / "all.trace").string()});
  EXPECT_EQ(traced.exit, 2);
  EXPECT_TRUE(contains(traced.err, "--strategy all prints one comparison table"));
}

TEST(CheckCommand, VersionHelpAndBoundsThatMeanNothing) {
  const auto v = run({"--version"});
  EXPECT_EQ(v.exit, 0);
  EXPECT_TRUE(contains(v.out, "sortcheck 0.")) << v.out;
  const auto h = run({"check", "--help"});
  EXPECT_EQ(h.exit, 0);
  EXPECT_TRUE(contains(h.out, "Exit status: 0 every checked property holds"));
  for (const auto& bad : std::vector<std::vector<std::string>>{{"--max-states", "0"},
                                                               {"--time-limit", "-1"},
                                                               {"--time-limit", "0"},
                                                               {"--memory-limit", "0"}}) {
    std::vector<std::string> args{"check", example("paper-section4.toml")};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = run(args);
    EXPECT_EQ(r.exit, 2) << bad[0] << " " << bad[1];
    EXPECT_TRUE(contains(r.err, bad[0])) << r.err;
  }
}

TEST(CheckCommand, AWitnessIsWrittenAsJsonAndReplays) {
  const auto json = temp_dir() / "witness.json";
  const auto r = run({"check", example("paper-section4.toml"), "--strategy", "priority",
                      "--witness", "--trace-json", json.string(), "--quiet"});
  ASSERT_EQ(r.exit, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(json));
  const auto replayed = run({"replay", json.string()});
  EXPECT_EQ(replayed.exit, 0) << replayed.err;
  EXPECT_TRUE(contains(replayed.out, "replay: ok, 20 steps"));
}

/// Counts the `<line>` elements of class `cls` anywhere under `tree`.
[[nodiscard]] int count_lines(const boost::property_tree::ptree& tree, const std::string& cls) {
  int n = 0;
  for (const auto& [name, child] : tree) {
    if (name == "line" && child.get<std::string>("<xmlattr>.class", "") == cls) ++n;
    n += count_lines(child, cls);
  }
  return n;
}

TEST(CheckCommand, TheMessageSequenceChartHasALifelinePerAgentAndAnArrowPerMessage) {
  const auto svg = temp_dir() / "section4.svg";
  const auto r = run({"check", example("paper-section4.toml"), "--msc", svg.string(), "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  boost::property_tree::ptree doc;
  ASSERT_NO_THROW(boost::property_tree::read_xml(svg.string(), doc));  // Well-formed XML.
  EXPECT_EQ(count_lines(doc, "lifeline"), 4);
  // The trace's own count: "messages sent: help 6, will-help 2, accept 2, ..., sub-fin 6, busy 4".
  EXPECT_TRUE(contains(r.out,
                       "messages sent: help 6, will-help 2, accept 2, reject 0, sub-fin 6, "
                       "busy 4,"));
  EXPECT_EQ(count_lines(doc, "message"), 6 + 2 + 2 + 6 + 4);
  EXPECT_TRUE(contains(sortcheck::cli::testing::read_text(svg), "deadlock: every agent waits"));
  // A run that holds draws its shortest finishing run.
  const auto fine = temp_dir() / "priority.svg";
  ASSERT_EQ(run({"check", example("paper-section4.toml"), "--strategy", "priority", "--msc",
                 fine.string(), "--quiet"})
                .exit,
            0);
  boost::property_tree::ptree finished;
  ASSERT_NO_THROW(boost::property_tree::read_xml(fine.string(), finished));
  EXPECT_EQ(count_lines(finished, "lifeline"), 4);
  EXPECT_GT(count_lines(finished, "message"), 20);
}

// ---- Internal errors (issue 20): never bad input, never a verdict ---------------------

TEST(CheckCommand, TwoObjectsOfOneFinderHoldWithAndWithoutTheReduction) {
  // The reduction once asked select-help of a queue the engine never builds and feasible
  // threw; the CLI called that bad input (exit 2).
  const std::string file = std::string(SORTCHECK_TEST_DATA_DIR) + "/two-objects-one-finder.toml";
  for (const auto& [reduce, states] :
       {std::pair{"none", "states: 320\n"}, {"por", "states: 235\n"}}) {
    const auto r = run({"check", file, "--semantics", "async", "--strategy", "feasible", "--reduce",
                        reduce, "--quiet"});
    EXPECT_EQ(r.exit, 0) << reduce << r.err;
    EXPECT_TRUE(contains(r.out, "result: holds")) << reduce << r.out;
    EXPECT_TRUE(contains(r.out, states)) << reduce << r.out;
  }
}

/// A property that fails as a defect would: it throws once an object is found.
bool throws_once_an_object_is_found(const sortcheck::model::ObjectSortingModel&,
                                    const sortcheck::model::WorldState& s) {
  for (const auto& o : s.objects)
    if (o.status != sortcheck::model::ObjectStatus::Unfound)
      throw std::logic_error("injected failure");
  return true;
}

TEST(CheckCommand, AnExceptionInsideTheSearchIsAnInternalErrorWithItsTraceNeverAVerdict) {
  for (const std::string semantics : {"sync", "async"}) {
    sortcheck::cli::CheckRequest req;
    req.scenario = example("paper-section4.toml");
    req.run.semantics = semantics;
    req.explorer = [](const sortcheck::model::ObjectSortingModel& m,
                      std::span<const sortcheck::properties::Property> props,
                      const sortcheck::checker::CheckOptions& options) {
      std::vector<sortcheck::properties::Property> all(props.begin(), props.end());
      all.push_back({.name = "injected", .holds = &throws_once_an_object_is_found});
      return sortcheck::checker::explore(m, std::span<const sortcheck::properties::Property>(all),
                                         options);
    };
    std::ostringstream out, err;
    EXPECT_EQ(sortcheck::cli::run_check(req, out, err), sortcheck::cli::exit_internal) << err.str();
    EXPECT_TRUE(contains(err.str(), "internal error during the search: injected failure"))
        << err.str();
    EXPECT_TRUE(contains(out.str(), "result: incomplete\n")) << out.str();
    EXPECT_TRUE(contains(out.str(), "bound: internal-error")) << out.str();
    EXPECT_TRUE(contains(out.str(), "detail: injected failure")) << out.str();
    // The trace to the state whose expansion failed: its last state has found nothing yet.
    EXPECT_TRUE(contains(out.str(), "run to the state where sortcheck failed (internal error)"))
        << out.str();
    EXPECT_TRUE(contains(out.str(), "internal error while expanding it: injected failure"))
        << out.str();
  }
}

TEST(CheckCommand, StrategyAllWithAnApproximateStoreSaysApproximateAtTheTopLevel) {
  const auto json = run({"check", example("paper-section4.toml"), "--strategy", "all", "--store",
                         "hash-compaction", "--json", "--quiet"});
  const auto j = last_line_json(json.out);
  EXPECT_EQ(j.value("approximate", false), true) << json.out;
  for (const auto& row : j["comparison"]) EXPECT_EQ(row.value("approximate", false), true);
  const auto text = run({"check", example("paper-section4.toml"), "--strategy", "all", "--store",
                         "hash-compaction", "--quiet"});
  EXPECT_TRUE(contains(text.out, "approximate: true (--store hash-compaction: no row can hold)"))
      << text.out;
  EXPECT_EQ(text.exit, json.exit);
}

TEST(CheckCommand, TheTerminationEdgeListKeepsToTheMemoryLimit) {
#ifndef NDEBUG
  GTEST_SKIP() << "the sanitizers' shadow memory is not the search's";
#else
  // The edge list termination needs grows by doubling: each doubling is asked of the same
  // budget as the store's, so the whole command peaks within the limit (issue 20).
  const auto r = run({"check", example("infeasible-4-4.toml"), "--strategy", "priority",
                      "--semantics", "async", "--property", "termination", "--memory-limit",
                      "40", "--json", "--quiet"});
  ASSERT_EQ(r.exit, 3) << r.err;
  const auto j = last_line_json(r.out);
  EXPECT_EQ(j["bound"], "memory-limit");
  // Before the edge list asked, 46 MiB here (and 276 MiB under a 200 MiB limit).
  EXPECT_LE(j["peak_memory_mb"].get<double>(), 40 * 1.05) << r.out;
#endif
}
