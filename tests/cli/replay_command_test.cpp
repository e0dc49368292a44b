/// `sortcheck replay`: a trace written by `check --trace-json` replays (exit 0); a trace
/// with an illegal step exits 1; a malformed one exits 2 (cli.md).

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>

#include "binary.hpp"

namespace {

using nlohmann::json;
using sortcheck::cli::testing::example;
using sortcheck::cli::testing::read_text;
using sortcheck::cli::testing::run;
using sortcheck::cli::testing::Run;
using sortcheck::cli::testing::temp_dir;
using sortcheck::cli::testing::write_text;

/// The JSON trace of the §4 deadlock under `semantics`, written once per process.
[[nodiscard]] const json& trace(const std::string& semantics) {
  static std::map<std::string, json> traces;
  if (const auto it = traces.find(semantics); it != traces.end()) return it->second;
  const auto file = temp_dir() / ("trace-" + semantics + ".json");
  const auto r =
      // One thread: the corruptions edit a fixed run (ChangedChoice needs a step with
      // choices); the parallel search may report another shortest counterexample.
      run({"check", example("paper-section4.toml"), "--semantics", semantics, "--threads", "1",
           "--property", "safety,deadlock,stuck", "--quiet", "--trace",
           (temp_dir() / "trace.txt").string(), "--trace-json", file.string()});
  EXPECT_EQ(r.exit, 1) << r.err;
  return traces[semantics] = json::parse(read_text(file));
}

[[nodiscard]] Run replay(const std::string& text) {
  const auto file = temp_dir() / "edited.json";
  write_text(file, text);
  return run({"replay", file.string()});
}

class ReplayRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(ReplayRoundTrip, TraceOfTheSection4DeadlockReplays) {
  const auto r = replay(trace(GetParam()).dump(1));
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.out.find("counterexample to deadlock"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("replay: ok"), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Semantics, ReplayRoundTrip, ::testing::Values("sync", "async"),
                         [](const auto& p) { return p.param; });

/// One corruption of the trace under `semantics`: an edit, then the first `keep`
/// characters of the result are written; and the exit status it must give.
struct Corruption {
  std::string name;
  std::string semantics;
  void (*edit)(json& t);
  int exit;
  std::size_t keep = std::string::npos;
};

[[nodiscard]] json& middle_step(json& t) { return t["steps"][t["steps"].size() / 2]; }

[[nodiscard]] json& first_choice(json& t) {
  for (auto& step : t["steps"])
    if (!step["action"]["choices"].empty()) return step["action"]["choices"][0];
  throw std::logic_error("the trace has no step with choices");
}

void unchanged(json&) {}

const Corruption corruptions[] = {
    {"ChangedAgent", "sync", [](json& t) { middle_step(t)["action"]["agent"] = 1; }, 1},
    {"ChangedKind", "sync", [](json& t) { middle_step(t)["action"]["kind"] = "step"; }, 1},
    {"AddedChoice", "sync", [](json& t) { middle_step(t)["action"]["choices"].push_back(0); }, 1},
    {"ChangedChoice", "async", [](json& t) { first_choice(t) = first_choice(t) == 0 ? 1 : 0; }, 1},
    {"ChangedStepState", "sync",
     [](json& t) {
       auto& hex = middle_step(t)["state"].get_ref<std::string&>();
       hex.back() = hex.back() == '0' ? '1' : '0';
     },
     1},
    {"ChangedInitialState", "sync", [](json& t) { t["initial"]["state"] = "00"; }, 1},
    {"NoSuchInitialState", "sync", [](json& t) { t["initial"]["index"] = 999; }, 1},
    {"Truncated", "sync", unchanged, 2, 1000},
    {"Empty", "sync", unchanged, 2, 0},
    {"NotAnObject", "sync",
     [](json& t) {
       t = json::array({1, 2});
     },
     2},
    {"MissingSteps", "sync", [](json& t) { t.erase("steps"); }, 2},
    {"MissingStepState", "sync", [](json& t) { middle_step(t).erase("state"); }, 2},
    {"MissingActionKind", "sync", [](json& t) { middle_step(t)["action"].erase("kind"); }, 2},
    {"UnknownActionKind", "sync", [](json& t) { middle_step(t)["action"]["kind"] = "jump"; }, 2},
    {"NegativeAgent", "sync", [](json& t) { middle_step(t)["action"]["agent"] = -1; }, 2},
    {"StringChoice", "sync", [](json& t) { middle_step(t)["action"]["choices"].push_back("x"); },
     2},
    {"WrongFormat", "sync", [](json& t) { t["format"] = "other-trace"; }, 2},
    {"WrongVersion", "sync", [](json& t) { t["version"] = 3; }, 2},
    {"OldVersion", "sync", [](json& t) { t["version"] = 1; }, 2},
    {"UnknownStrategy", "sync", [](json& t) { t["strategy"] = "nope"; }, 2},
    {"ZeroLatency", "sync", [](json& t) { t["latency"] = 0; }, 2},
    {"UnknownDetection", "sync", [](json& t) { t["detection"] = "sometimes"; }, 2},
    {"InvalidScenario", "sync", [](json& t) { t["scenario"]["toml"] = "colour = 1\n"; }, 2},
    {"UnknownProperty", "sync", [](json& t) { t["property"] = "nonexistent"; }, 2},
    // Every field must be the replayed run's, not only the actions and states.
    {"EditedStepText", "sync", [](json& t) { middle_step(t)["text"] = "something else"; }, 1},
    {"EditedAgentPhase", "sync",
     [](json& t) { t["steps"].back()["agents"][0]["phase"] = "SEARCHING"; }, 1},
    {"EditedMessageSent", "sync",
     [](json& t) {
       for (json& step : t["steps"])
         if (!step["sent"].empty()) {
           step["sent"] = json::array();
           return;
         }
     },
     1},
    {"AddedField", "sync", [](json& t) { t["verdict"] = "holds"; }, 1},
    {"NumericProperty", "sync", [](json& t) { t["property"] = 5; }, 2},
    // A timed claim needs the monitors the recorded run was not written with: its states
    // differ from the model's (it used to replay without them and crash).
    {"ClaimsATimedPropertyWithoutItsMonitors", "sync", [](json& t) { t["property"] = "fact1"; }, 1},
    // The run replays but does not show what the file claims (cli.md: exit 1).
    {"ClaimsAViolationItDoesNotShow", "sync",
     [](json& t) { t["property"] = "safety_channel_bound"; }, 1},
    {"ClaimsStuckOfAMovingState", "async",
     [](json& t) {
       t["property"] = "stuck";
       t["steps"].erase(t["steps"].size() - 1);  // One step short of the deadlock.
     },
     1},
};

void PrintTo(const Corruption& c, std::ostream* os) { *os << c.name; }

class ReplayCorrupted : public ::testing::TestWithParam<Corruption> {};

TEST_P(ReplayCorrupted, ExitsWithTheContractStatus) {
  json t = trace(GetParam().semantics);
  GetParam().edit(t);
  const auto r = replay(t.dump(1).substr(0, GetParam().keep));
  EXPECT_EQ(r.exit, GetParam().exit) << r.err;
  EXPECT_NE(r.err.find("edited.json"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Traces, ReplayCorrupted, ::testing::ValuesIn(corruptions),
                         [](const auto& p) { return p.param.name; });

TEST(ReplayCommand, NonexistentTraceExitsTwo) {
  const auto r = run({"replay", (temp_dir() / "no-such-trace.json").string()});
  EXPECT_EQ(r.exit, 2);
}

TEST(ReplayCommand, DetectionTraceReplaysInItsMode) {
  // Under detection the §4 deadlock is reached by design; the probe mode is in the trace.
  const auto file = temp_dir() / "trace-detection.json";
  const auto r =
      run({"check", example("paper-section4.toml"), "--strategy", "detection", "--detection",
           "probe", "--property", "deadlock", "--quiet", "--trace",
           (temp_dir() / "trace-detection.txt").string(), "--trace-json", file.string()});
  ASSERT_EQ(r.exit, 1) << r.err;
  json t = json::parse(read_text(file));
  EXPECT_EQ(t["detection"], "probe");
  EXPECT_EQ(replay(t.dump()).exit, 0);
}

}  // namespace

namespace {

TEST(ReplayCommand, TraceReplaysUnderItsReading) {
  // search-first changes the run: replayed under the defaults, the states would differ.
  const auto file = temp_dir() / "trace-reading.json";
  const auto r = run({"check", example("paper-section4.toml"), "--variant",
                      "module-order=search-first", "--property", "deadlock", "--quiet", "--trace",
                      (temp_dir() / "trace-reading.txt").string(), "--trace-json", file.string()});
  ASSERT_EQ(r.exit, 1) << r.err;
  json t = json::parse(read_text(file));
  EXPECT_EQ(t["readings"]["module-order"], "search-first");
  EXPECT_EQ(replay(t.dump()).exit, 0);
  t["readings"]["module-order"] = "communication-first";
  EXPECT_EQ(replay(t.dump()).exit, 1);  // Another reading: the recorded states do not follow.
  t["readings"]["module-order"] = "whenever";
  EXPECT_EQ(replay(t.dump()).exit, 2);
}

}  // namespace

TEST(ReplayCommand, DrawsAnyJsonTraceAsCheckDoes) {
  const auto file = temp_dir() / "section4-draw.json";
  write_text(file, trace("sync").dump(1));
  const auto html = temp_dir() / "replayed.html", msc = temp_dir() / "replayed.svg";
  const auto r = run({"replay", file.string(), "--strategy", "priority", "--html", html.string(),
                      "--msc", msc.string()});
  EXPECT_EQ(r.exit, 1) << r.err;  // The drawing is of the schedule replayed under priority.
  EXPECT_NE(read_text(msc).find("<svg"), std::string::npos);
  EXPECT_NE(read_text(html).find("replayed under priority"), std::string::npos);
  EXPECT_EQ(run({"replay", file.string(), "--html", temp_dir().string()}).exit, 2);
}

TEST(ReplayCommand, AReadableTraceIsNamedAsOneNotAJsonError) {
  const auto file = temp_dir() / "section4.trace";
  ASSERT_EQ(
      run({"check", example("paper-section4.toml"), "--quiet", "--trace", file.string()}).exit, 1);
  const auto r = run({"replay", file.string()});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("this is a readable trace (check --trace); replay reads the JSON one that "
                       "check --trace-json writes"),
            std::string::npos)
      << r.err;
}

TEST(ReplayCommand, UnderAnotherStrategyTheScheduleSaysWhetherTheViolationSurvives) {
  const auto file = temp_dir() / "section4-base.json";
  write_text(file, trace("sync").dump(1));
  const auto same = run({"replay", file.string(), "--strategy", "base"});
  EXPECT_EQ(same.exit, 0) << same.err;
  EXPECT_NE(same.out.find("replays, all 6 steps, through the same states"), std::string::npos);
  EXPECT_NE(same.out.find("the final state still violates deadlock"), std::string::npos);
  // Lin & Hsu §4.2: priority's select-help sends both helpers to o1; no deadlock at the end.
  const auto priority = run({"replay", file.string(), "--strategy", "priority"});
  EXPECT_EQ(priority.exit, 1);
  EXPECT_NE(priority.out.find("its states differing from step 3 on"), std::string::npos)
      << priority.out;
  EXPECT_NE(priority.out.find("the final state does not violate deadlock"), std::string::npos);
  // The run shown is the schedule replayed, not a counterexample, and the verdict says so.
  EXPECT_TRUE(priority.out.starts_with("the schedule of")) << priority.out;
  EXPECT_EQ(priority.out.find("deadlock violated"), std::string::npos) << priority.out;
  EXPECT_NE(priority.out.find("the schedule of a counterexample to deadlock under base, replayed "
                              "under priority"),
            std::string::npos);
  EXPECT_NE(priority.out.find("final state (t=6): deadlock not violated"), std::string::npos);
  EXPECT_NE(
      priority.out.find("result: the counterexample does not carry over to priority (exit 1)"),
      std::string::npos);
  EXPECT_NE(same.out.find("result: the counterexample carries over to base (exit 0)"),
            std::string::npos);
  const auto help = run({"replay", "--help"});
  EXPECT_NE(help.out.find("the counterexample carries over"), std::string::npos);
  // Under async the schedule names single agents' steps, which another set may not take.
  const auto async_file = temp_dir() / "section4-async.json";
  write_text(async_file, trace("async").dump(1));
  const auto diverged = run({"replay", async_file.string(), "--strategy", "priority"});
  EXPECT_EQ(diverged.exit, 1);
  EXPECT_NE(diverged.out.find("diverges at step"), std::string::npos) << diverged.out;
  EXPECT_EQ(run({"replay", file.string(), "--strategy", "nosuch"}).exit, 2);
}
