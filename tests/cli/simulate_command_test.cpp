/// `sortcheck simulate` and `sortcheck generate`: the same seed gives the same CSV at any
/// thread count, a strategy set broken on purpose is caught on a scenario far too large to
/// explore and its trace replays, violations and bounds give check's exit statuses, and
/// bad input exits 2 naming the problem.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "binary.hpp"
#include "cli/commands.hpp"
#include "cli/simulate.hpp"
#include "model/strategies/base.hpp"
#include "tests/properties/broken_sets.hpp"

namespace {

using sortcheck::cli::testing::address_space_limits_apply;
using sortcheck::cli::testing::AddressSpaceLimit;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::read_text;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::temp_dir;
using sortcheck::cli::testing::write_text;
namespace model = sortcheck::model;

/// A random family at the paper's scale but for M: 30 agents, 60 objects, n_i in 1..3.
constexpr const char* thirty_agents = R"(
name = "thirty"
[generate]
width = 100
height = 100
agents = 30
objects = [40, 60]
agents_needed = [1, 3]
)";

[[nodiscard]] std::string family_file(const std::string& name, const std::string& text) {
  const auto path = temp_dir() / name;
  write_text(path, text);
  return path.string();
}

TEST(SimulateCommand, TheSameSeedGivesTheSameCsvAtAnyThreadCount) {
  const std::string family = family_file("thirty.toml", thirty_agents);
  std::string csv[2];
  for (int t = 0; t < 2; ++t) {
    const auto file = temp_dir() / fmt::format("threads{}.csv", t + 1);
    const auto r =
        run({"simulate", family, "--runs", "6", "--seed", "11", "--strategy", "detection,priority",
             "--threads", std::to_string(t + 1), "--csv", file.string(), "--quiet"});
    ASSERT_EQ(r.exit, 0) << r.err << r.out;
    EXPECT_NE(r.out.find("result: no violation found"), std::string::npos) << r.out;
    csv[t] = read_text(file);
  }
  EXPECT_EQ(csv[0], csv[1]);
  // A header and a row per (point, run, set): 2 points x 6 runs x 2 sets.
  EXPECT_EQ(std::count(csv[0].begin(), csv[0].end(), '\n'), 1 + 2 * 6 * 2);
  EXPECT_EQ(csv[0].rfind("point,run,strategy,semantics,agents,objects,", 0), 0u);
  // Another seed draws other runs.
  const auto other = temp_dir() / "seed12.csv";
  ASSERT_EQ(run({"simulate", family, "--runs", "6", "--seed", "12", "--strategy",
                 "detection,priority", "--csv", other.string(), "--quiet"})
                .exit,
            0);
  EXPECT_NE(read_text(other), csv[0]);
}

TEST(SimulateCommand, ASetsRunsDoNotDependOnWhichOtherSetsRun) {
  const std::string family = family_file("thirty-alone.toml", thirty_agents);
  const auto both = temp_dir() / "both.csv", alone = temp_dir() / "alone.csv";
  ASSERT_EQ(run({"simulate", family, "--runs", "3", "--strategy", "base,priority", "--csv",
                 both.string(), "--quiet"})
                .exit,
            0);
  ASSERT_EQ(run({"simulate", family, "--runs", "3", "--strategy", "priority", "--csv",
                 alone.string(), "--quiet"})
                .exit,
            0);
  std::istringstream lines(read_text(both));
  std::string line, priority_rows;
  while (std::getline(lines, line))
    if (line.find(",priority,") != std::string::npos) priority_rows += line + "\n";
  const std::string text = read_text(alone);
  EXPECT_EQ(text.substr(text.find('\n') + 1), priority_rows);
}

TEST(SimulateCommand, CommonDrawsGiveSetsThatActAlikeIdenticalRuns) {
  // examples/random/figure2.toml (n_i in 1..3) never deadlocks: base and detection then
  // act alike, so under common draws each case's two runs are one run; under independent
  // draws they are not (so the test could fail).
  const auto figure2 = example("random/figure2.toml");
  std::string csv[2];
  std::string out[2];
  const char* draws[] = {"common", "independent"};
  for (int d = 0; d < 2; ++d) {
    const auto file = temp_dir() / fmt::format("draws-{}.csv", draws[d]);
    const auto r = run({"simulate", figure2, "--runs", "1", "--strategy", "base,detection",
                        "--draws", draws[d], "--csv", file.string(), "--quiet"});
    ASSERT_EQ(r.exit, 0) << r.err << r.out;
    csv[d] = read_text(file);
    out[d] = r.out;
  }
  // Rows in (point, run, set) order: base's, then detection's, of each of the 50 cases.
  const auto same_runs = [](const std::string& text) {
    std::istringstream lines(text);
    std::string line, base;
    std::getline(lines, line);
    int cases = 0, same = 0;
    while (std::getline(lines, base) && std::getline(lines, line)) {
      ++cases;
      auto without_set = [](const std::string& row, const std::string& set) {
        const std::size_t at = row.find("," + set + ",");
        return at == std::string::npos ? row : row.substr(0, at) + row.substr(at + set.size() + 1);
      };
      if (without_set(base, "base") == without_set(line, "detection")) ++same;
    }
    return std::pair(cases, same);
  };
  EXPECT_EQ(same_runs(csv[0]), std::pair(50, 50));
  EXPECT_LT(same_runs(csv[1]).second, 50);
  EXPECT_NE(out[0].find("paired detection against base, 50 cases without a deadlock (both "
                        "finished): 50 equal, 0 faster, 0 slower"),
            std::string::npos)
      << out[0];
  EXPECT_NE(out[0].find("time +0.00% (95% CI +0.00 to +0.00%"), std::string::npos) << out[0];
  EXPECT_NE(out[0].find("seed 1, common draws"), std::string::npos) << out[0];
  EXPECT_NE(csv[0].find(",common,"), std::string::npos);
}

using sortcheck::testing::TakesEveryOffer;

TEST(SimulateCommand, CatchesABrokenSetOnAScenarioTooLargeToExploreAndTheTraceReplays) {
  const std::string family = family_file("thirty-broken.toml", thirty_agents);
  const auto out_dir = temp_dir() / "broken-traces";
  const model::StrategyTable broken[] = {model::table_of<TakesEveryOffer>()};
  sortcheck::cli::SimulateRequest req{.input = family,
                                      .strategies = {"takes-every-offer"},
                                      .runs = 2,
                                      .seed = 5,
                                      .threads = 2,
                                      .out_dir = out_dir.string(),
                                      .json = true,
                                      .progress = false};
  std::ostringstream out, err;
  ASSERT_EQ(sortcheck::cli::run_simulate(req, out, err, broken), 1) << err.str() << out.str();
  const auto summary = nlohmann::json::parse(out.str());
  EXPECT_EQ(summary["result"], "violated");
  EXPECT_GT(summary["strategies"]["takes-every-offer"]["violated"].get<int>(), 0);
  EXPECT_EQ(summary["strategies"]["takes-every-offer"]["violated_by"].size(), 1u) << summary;
  // Each violating run left a trace and the scenario it was drawn on.
  std::vector<std::filesystem::path> traces;
  for (const auto& f : std::filesystem::directory_iterator(out_dir))
    if (f.path().string().ends_with(".trace.json")) traces.push_back(f.path());
  ASSERT_FALSE(traces.empty());
  for (const auto& trace : traces) {
    auto scenario = trace.string();
    scenario.replace(scenario.size() - std::string(".takes-every-offer.trace.json").size(),
                     std::string::npos, ".toml");
    EXPECT_TRUE(std::filesystem::exists(scenario)) << scenario;
    std::ostringstream replayed, replay_err;
    ASSERT_EQ(sortcheck::cli::run_replay(trace.string(), replayed, replay_err, broken), 0)
        << replay_err.str();
    EXPECT_NE(replayed.str().find("safety_groups_within_need"), std::string::npos);
    EXPECT_EQ(replayed.str().find("does not violate"), std::string::npos);
  }
  // The same runs under the set it breaks: nothing to report.
  req.strategies = {"base"};
  req.json = false;
  std::ostringstream fine, fine_err;
  EXPECT_EQ(sortcheck::cli::run_simulate(req, fine, fine_err), 0) << fine.str() << fine_err.str();
}

TEST(SimulateCommand, TheSectionFourDeadlockIsAViolationWithAReplayableTrace) {
  const auto out_dir = temp_dir() / "section4-traces";
  const auto csv = temp_dir() / "section4.csv";
  const auto r = run({"simulate", example("paper-section4.toml"), "--runs", "3", "--out",
                      out_dir.string(), "--csv", csv.string(), "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err << r.out;
  // Each run reaches the paper's configuration after the 6 time units of §4 and stays.
  const std::string rows = read_text(csv);
  EXPECT_NE(rows.find("0,0,base,sync,4,2,4,2,violated,stuck,6,6,1,6,"), std::string::npos) << rows;
  // The summary names the property each violation broke.
  EXPECT_NE(r.out.find("strategy base: 3 runs, 0 finished, 0 stuck, 3 violated (stuck 3)"),
            std::string::npos)
      << r.out;
  const auto trace = out_dir / "paper-section4.r0.base.trace.json";
  ASSERT_TRUE(std::filesystem::exists(trace));
  const auto replayed = run({"replay", trace.string()});
  EXPECT_EQ(replayed.exit, 0) << replayed.err;
  EXPECT_NE(replayed.out.find("stuck"), std::string::npos);
  // Priority avoids it (Lin & Hsu §4.2): no violation in these runs.
  EXPECT_EQ(run({"simulate", example("paper-section4.toml"), "--runs", "20", "--strategy",
                 "priority", "--semantics", "async", "--quiet"})
                .exit,
            0);
}

TEST(SimulateCommand, ARunCutByTheStepBoundIsIncomplete) {
  const auto r = run({"simulate", example("feasible-3-2.toml"), "--runs", "2", "--strategy",
                      "priority", "--max-steps", "2", "--quiet"});
  EXPECT_EQ(r.exit, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("result: incomplete"), std::string::npos);
  EXPECT_NE(r.out.find("2 cut"), std::string::npos);
}

TEST(SimulateCommand, TerminationIsNotClaimedFromRandomRuns) {
  const auto r = run({"simulate", example("feasible-3-2.toml"), "--runs", "2", "--strategy",
                      "priority", "--property", "safety,termination", "--quiet"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.err.find("termination"), std::string::npos);
  EXPECT_NE(r.out.find("not checked: termination"), std::string::npos);
}

TEST(SimulateCommand, ATimeLimitStopsTheWholeCommandAndTheRunCountIsSaidFirst) {
  const auto timed = run({"simulate", example("random/deadlocks.toml"), "--runs", "1000",
                          "--time-limit", "1", "--max-traces", "0", "--json", "--quiet"});
  const auto j = nlohmann::json::parse(timed.out);
  EXPECT_EQ(j["bound"], "time-limit") << timed.out;
  EXPECT_LT(j["strategies"]["base"]["runs"].get<std::uint64_t>(), 30000u);
  EXPECT_GE(j["seconds"].get<double>(), 1.0);  // The command's wall time.
  const auto said = run({"simulate", example("paper-section4.toml"), "--runs", "3", "--strategy",
                         "base,priority", "--max-traces", "0"});
  EXPECT_TRUE(said.err.starts_with("simulate: 6 runs (3 cases x 2 strategy sets)")) << said.err;
}

TEST(SimulateCommand, BadInputExitsTwoNamingTheProblem) {
  const std::string good = family_file("good.toml", thirty_agents);
  const std::string bad_key = family_file("bad-key.toml",
                                          "[generate]\nwidth = 10\nheight = 10\n"
                                          "agents = 4\nobjects = 3\nspeed = 2\n");
  const std::string no_tiling =
      family_file("no-tiling.toml", "[generate]\nwidth = 2\nheight = 2\nagents = 5\nobjects = 1\n");
  const std::string too_many =
      family_file("too-many.toml", "[generate]\nwidth = 2\nheight = 2\nagents = 2\nobjects = 9\n");
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"simulate", bad_key}, "bad-key.toml:6: unknown key 'speed'"},
      {{"simulate", no_tiling}, "cannot tile"},
      {{"simulate", too_many}, "do not fit"},
      {{"simulate", good, "--strategy", "nosuch"}, "unknown strategy 'nosuch'"},
      {{"simulate", good, "--strategy", "base,base"}, "named twice"},
      {{"simulate", good, "--runs", "0"}, "--runs"},
      {{"simulate", good, "--semantics", "async", "--property", "lemma1"}, "lemma1"},
      {{"simulate", good, "--variant", "nosuch=1"}, "nosuch"},
      {{"simulate", example("families/quadrants-4x2.toml")}, "sweep"},
      {{"simulate", "/nonexistent.toml"}, "not a readable file"},
      {{"generate", example("paper-section4.toml")}, "not a random family"},
      // Once a thread per run started (std::system_error), and seeds out of range ran
      // under 2^64 - 1 (the command line saturates).
      {{"simulate", good, "--runs", "2", "--threads", "100000"}, "--threads must be between"},
      {{"simulate", good, "--runs", "2", "--seed", "-1"}, "--seed must be between 0 and"},
      {{"simulate", good, "--runs", "2", "--seed", "18446744073709551616"}, "--seed must be"},
      {{"simulate", good, "--runs", "2", "--seed", "100000000000000000000000"}, "--seed must be"},
      {{"generate", good, "--seed", "-1"}, "--seed must be between 0 and"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.exit, 2) << c.args[1] << " " << r.out;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
}

TEST(SimulateCommand, KeepsNothingPerRunSoAHugeRunCountStartsAndSummarises) {
  if (!address_space_limits_apply) GTEST_SKIP() << "no address-space limit under ASan";
  // 10^9 runs once allocated a record per run up front: std::bad_alloc, exit 134, under a
  // 6 GB address space. Now the runs stream: interrupted, the summary covers those done.
  const auto out = temp_dir() / "huge.out", csv = temp_dir() / "huge.csv";
  int pid = 0;
  {
    const AddressSpaceLimit limit(6'000'000'000);
    pid = sortcheck::cli::testing::start({"simulate", example("paper-section4.toml"), "--runs",
                                          "1000000000", "--threads", "2", "--max-traces", "0",
                                          "--csv", csv.string(), "--quiet"},
                                         out);
  }
  EXPECT_EQ(sortcheck::cli::testing::signal_after(pid, SIGINT, 1500), 1);  // Violations seen.
  const std::string text = read_text(out);
  EXPECT_NE(text.find("bound: interrupted, "), std::string::npos) << text;
  EXPECT_NE(text.find(" of 1000000000 runs done"), std::string::npos) << text;
  // Every run summarised is a row of the CSV, in order.
  const std::string rows = read_text(csv);
  const auto lines = std::count(rows.begin(), rows.end(), '\n');
  ASSERT_GT(lines, 1);
  EXPECT_NE(text.find(fmt::format("runs: {} (", lines - 1)), std::string::npos) << text;
  EXPECT_NE(rows.find(fmt::format("\n0,{},base,", lines - 2)), std::string::npos);
}

TEST(SimulateCommand, TheSummarysSpreadIsTheCsvsFinishTimes) {
  // Mean, sd and median from counts per finish time, as they were from every run's.
  const std::string family = family_file("spread.toml", thirty_agents);
  const auto csv = temp_dir() / "spread.csv";
  const auto r = run({"simulate", family, "--runs", "9", "--strategy", "priority", "--csv",
                      csv.string(), "--json", "--quiet"});
  ASSERT_EQ(r.exit, 0) << r.err;
  std::vector<double> steps;
  std::istringstream lines(read_text(csv));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells[8] == "finished") steps.push_back(std::stod(cells[10]));
  }
  ASSERT_EQ(steps.size(), 18u);
  double mean = 0, sd = 0;
  for (const double x : steps) mean += x;
  mean /= static_cast<double>(steps.size());
  for (const double x : steps) sd += (x - mean) * (x - mean);
  sd = std::sqrt(sd / static_cast<double>(steps.size() - 1));
  std::sort(steps.begin(), steps.end());
  const auto finish = nlohmann::json::parse(r.out)["strategies"]["priority"]["finish"];
  EXPECT_DOUBLE_EQ(finish["mean"].get<double>(), mean);
  EXPECT_NEAR(finish["sd"].get<double>(), sd, 1e-9 * sd);
  EXPECT_DOUBLE_EQ(finish["median"].get<double>(), (steps[8] + steps[9]) / 2);
}

/// select-help raises `E`: a defect (or no memory) inside a run, not while the model is
/// built (which asks select-partners only).
template <class E>
struct Raises : model::Base {
  static constexpr std::string_view name = "raises";
  static constexpr std::string_view summary = "broken on purpose: select-help throws";
  static model::HelpChoice select_help(const model::LocalView&,
                                       std::span<const model::HelpRequest>) {
    if constexpr (std::is_same_v<E, std::bad_alloc>)
      throw std::bad_alloc();
    else
      throw E("injected in select-help");
  }
};

TEST(SimulateCommand, AnExceptionInARunIsAnInternalErrorNamingTheRunAndItsSeed) {
  // std::invalid_argument once passed for bad input (exit 2), and any other escaped.
  const model::StrategyTable raises[] = {model::table_of<Raises<std::invalid_argument>>()};
  const auto csv = temp_dir() / "raises.csv";
  sortcheck::cli::SimulateRequest req{.input = example("paper-section4.toml"),
                                      .strategies = {"raises"},
                                      .runs = 50,
                                      .seed = 7,
                                      .threads = 2,
                                      .csv_file = csv.string(),
                                      .progress = false};
  std::ostringstream out, err;
  EXPECT_EQ(sortcheck::cli::run_simulate(req, out, err, raises), 4) << err.str();
  EXPECT_EQ(out.str(), "");  // No verdict.
  EXPECT_NE(err.str().find("internal error"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("run 0 of point 0 under --strategy raises, drawn from --seed 7"),
            std::string::npos)
      << err.str();
  EXPECT_NE(err.str().find("injected in select-help"), std::string::npos) << err.str();
}

TEST(SimulateCommand, RunningOutOfMemoryInARunEndsIncompleteWithTheSummary) {
  const model::StrategyTable raises[] = {model::table_of<Raises<std::bad_alloc>>()};
  sortcheck::cli::SimulateRequest req{.input = example("paper-section4.toml"),
                                      .strategies = {"raises"},
                                      .runs = 50,
                                      .threads = 2,
                                      .progress = false};
  std::ostringstream out, err;
  EXPECT_EQ(sortcheck::cli::run_simulate(req, out, err, raises), 3) << err.str();
  EXPECT_NE(out.str().find("result: incomplete\nbound: memory, 0 of 50 runs done\n"),
            std::string::npos)
      << out.str();
}

TEST(SimulateCommand, TracesStayUnderMaxTraceBytesAndTheOneLeftOutIsNamed) {
  // Seed 1, two runs per point: three runs end stuck, their traces 6.3, 4.7 and 15.6 MB
  // (with their scenarios), in that order; 12 MB holds the first two. Without a cap such a
  // family wrote 575 MB of traces, one of 122 MB (issue 24).
  const auto dir = temp_dir() / "capped-traces";
  const auto r = run({"simulate", example("random/deadlocks.toml"), "--runs", "2", "--out",
                      dir.string(), "--max-trace-bytes", "12MB", "--json", "--quiet"});
  ASSERT_EQ(r.exit, 1) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  const auto& traces = summary["traces"];
  EXPECT_EQ(traces["max_trace_bytes"], 12'000'000);
  EXPECT_EQ(traces["written"], 2) << traces.dump();
  std::uintmax_t bytes = 0;
  int written = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    bytes += f.file_size();
    written += f.path().string().ends_with(".trace.json") ? 1 : 0;
  }
  EXPECT_EQ(written, 2);
  EXPECT_LE(bytes, 12'000'000u);
  EXPECT_EQ(traces["bytes"], bytes);
  // The one left out, in the summary and on stderr (--quiet and --json silence neither).
  ASSERT_TRUE(traces.contains("not_written")) << traces.dump();
  EXPECT_EQ(traces["not_written"]["property"], "stuck");
  EXPECT_EQ(traces["not_written"]["run"], 0);
  EXPECT_EQ(traces["not_written"]["point"], 9);
  EXPECT_NE(r.err.find("would pass --max-trace-bytes 12.0 MB"), std::string::npos) << r.err;
  // Each written trace replays.
  for (const auto& f : std::filesystem::directory_iterator(dir))
    if (f.path().string().ends_with(".trace.json")) {
      const auto replayed = run({"replay", f.path().string()});
      EXPECT_EQ(replayed.exit, 0) << replayed.err;
      EXPECT_NE(replayed.out.find("replay: ok"), std::string::npos) << replayed.out;
    }
}

TEST(GenerateCommand, WritesTheScenariosSimulateDrawsAndCheckReadsThem) {
  const std::string family =
      family_file("small.toml",
                  "name = \"small\"\n[generate]\nwidth = 4\nheight = 2\nagents = 4\n"
                  "objects = 3\nagents_needed = [2, 4]\n");
  const auto dir = temp_dir() / "generated";
  const auto r = run({"generate", family, "--count", "3", "--seed", "1", "--out", dir.string()});
  ASSERT_EQ(r.exit, 0) << r.err;
  for (int i = 0; i < 3; ++i) {
    const auto file = dir / fmt::format("small-n4-m3-r{}.toml", i);
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    // Small enough to check exhaustively: a generated case is an ordinary scenario.
    const auto checked = run({"check", file.string(), "--property", "safety", "--quiet"});
    EXPECT_EQ(checked.exit, 0) << checked.out << checked.err;
  }
  // Run r of simulate is drawn on the scenario generate wrote as r.
  const auto trace_dir = temp_dir() / "small-traces";
  // Seed 1 deadlocks two of the three (pinned), so two scenarios are written beside traces.
  const auto sim = run({"simulate", family, "--runs", "3", "--seed", "1", "--strategy", "base",
                        "--property", "deadlock", "--out", trace_dir.string(), "--quiet"});
  ASSERT_EQ(sim.exit, 1) << sim.out << sim.err;
  int compared = 0;
  for (const auto& f : std::filesystem::directory_iterator(trace_dir))
    if (f.path().extension() == ".toml") {
      const std::string drawn = read_text(f.path());
      const std::string written = read_text(dir / f.path().filename());
      EXPECT_EQ(drawn.substr(drawn.find("[area]")), written.substr(written.find("[area]")));
      ++compared;
    }
  EXPECT_EQ(compared, 2);
}

}  // namespace
