// `sortcheck explore`'s JSON API (cli/explore.hpp): served in-process on a free port, walked
// along the §4 deadlock that `check` reports, and the binary's start, errors and Ctrl-C.

#include <gtest/gtest.h>

#include <httplib.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <regex>
#include <sstream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/explore.hpp"
#include "cli/files.hpp"
#include "config/scenario_file.hpp"
#include "tests/cli/binary.hpp"

namespace sortcheck::cli {
namespace {

using nlohmann::json;
namespace t = testing;

const std::string section4 = std::string(SORTCHECK_EXAMPLES_DIR) + "/paper-section4.toml";

[[nodiscard]] config::RunConfig configured(const std::string& file,
                                           const config::RunSettings& settings = {}) {
  return config::configure(config::parse_scenario(read_file(file), file), settings);
}

/// `check`'s counterexample on the §4 example: its JSON trace and its action path.
struct Checked {
  json trace;
  std::string path;
};
[[nodiscard]] Checked check_section4(const std::string& semantics) {
  CheckRequest req;
  req.scenario = section4;
  req.run.semantics = semantics;
  req.progress = false;
  req.trace_json_file = (t::temp_dir() / ("explore-" + semantics + ".json")).string();
  std::ostringstream out, err;
  EXPECT_EQ(run_check(req, out, err), exit_violated) << err.str();
  std::smatch m;
  const std::string text = out.str();
  EXPECT_TRUE(std::regex_search(text, m, std::regex("action path: ([0-9/]+)")));
  return {json::parse(t::read_text(req.trace_json_file)), m[1]};
}

/// An explorer served on a free port of 127.0.0.1 while it lives.
class Served {
 public:
  explicit Served(config::RunConfig c, const std::string& file = section4)
      : session_(std::move(c), file, 30), server_(session_) {
    port_ = server_.bind(0);
    EXPECT_GT(port_, 0);
    thread_ = std::thread([this] { server_.listen(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60, 0);
  }
  ~Served() {
    server_.stop();
    thread_.join();
  }
  Served(const Served&) = delete;
  Served& operator=(const Served&) = delete;
  ExploreSession& session() { return session_; }
  /// GET `target`: its status and its body as JSON.
  [[nodiscard]] std::pair<int, json> get(const std::string& target) {
    // The server may not have entered its loop yet; it has bound, so this only waits.
    for (int attempt = 0; attempt < 50; ++attempt) {
      if (auto res = client_->Get(target)) return {res->status, json::parse(res->body)};
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "no answer to " << target;
    return {0, json()};
  }
  [[nodiscard]] httplib::Client& client() { return *client_; }

 private:
  ExploreSession session_;
  ExploreServer server_;
  int port_ = -1;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

/// The state's agents, objects, messages in flight and queued helps, as the trace has them.
[[nodiscard]] json world_of(const json& step) {
  return {{"agents", step["agents"]},
          {"objects", step["objects"]},
          {"in_flight", step["in_flight"]},
          {"queued", step["queued"]}};
}

void follow_the_deadlock(const std::string& semantics) {
  const Checked checked = check_section4(semantics);
  config::RunSettings settings;
  settings.semantics = semantics;
  Served served(configured(section4, settings));
  auto [status, state] = served.get("/api/state?path=0");
  ASSERT_EQ(status, 200) << state.dump();
  EXPECT_EQ(world_of(state["world"]), world_of(checked.trace["initial"]));
  // Each step of the trace is the action listed with its text: that one is taken.
  for (const json& step : checked.trace["steps"]) {
    const json* taken = nullptr;
    for (const json& a : state["actions"])
      if (a["text"] == step["text"]) taken = &a;
    ASSERT_NE(taken, nullptr) << "no action '" << step["text"] << "' at " << state["path"];
    const std::string next =
        state["path"].get<std::string>() + "/" + std::to_string((*taken)["index"].get<int>());
    std::tie(status, state) = served.get("/api/state?path=" + next);
    ASSERT_EQ(status, 200) << state.dump();
    EXPECT_EQ(world_of(state["world"]), world_of(step)) << "at " << next;
  }
  EXPECT_EQ(state["path"], checked.path);
  // Every agent waiting, as Fig. 1 spells it: WAITING, or I-WAITING for an object it found.
  for (const json& agent : state["world"]["agents"])
    EXPECT_TRUE(agent["phase"] == "WAITING" || agent["phase"] == "I-WAITING") << agent;
  EXPECT_TRUE(state["deadlock"].get<bool>());
  bool stuck_fails = false;
  for (const json& p : state["properties"])
    if (p["name"] == "stuck") stuck_fails = p["verdict"] == "fails";
  EXPECT_TRUE(stuck_fails) << state["properties"].dump();
  EXPECT_TRUE(state["actions"].empty() ||
              std::all_of(state["actions"].begin(), state["actions"].end(),
                          [](const json& a) { return a["unchanged"].get<bool>(); }));
}

TEST(Explore, FollowsTheSection4DeadlockToEveryAgentWaitingUnderSync) {
  follow_the_deadlock("sync");
}

TEST(Explore, FollowsTheSection4DeadlockToEveryAgentWaitingUnderAsync) {
  follow_the_deadlock("async");
}

TEST(Explore, TheSelectHelpDecisionIsLabelledInTheTracesWords) {
  const Checked checked = check_section4("sync");
  Served served(configured(section4));
  // Somewhere along the run a decision of the strategy is listed with its action.
  std::string path = "0";
  bool seen = false;
  for (const std::string& index : [&] {
         std::vector<std::string> parts;
         std::stringstream in(checked.path.substr(2));
         for (std::string p; std::getline(in, p, '/');) parts.push_back(p);
         return parts;
       }()) {
    const auto [status, state] = served.get("/api/state?path=" + path);
    ASSERT_EQ(status, 200);
    for (const json& a : state["actions"])
      for (const json& note : a["notes"])
        if (note.get<std::string>().find("select-help:") != std::string::npos) seen = true;
    path += "/" + index;
  }
  EXPECT_TRUE(seen);
}

TEST(Explore, ABadPathIsABadRequestNamingIt) {
  Served served(configured(section4));
  for (const std::string bad : {"0/99", "1", "0/x", "0//1", "-1"}) {
    const auto [status, body] = served.get("/api/state?path=" + bad);
    EXPECT_EQ(status, 400) << bad;
    EXPECT_NE(body["error"].get<std::string>().find("action path"), std::string::npos)
        << body.dump();
  }
  const auto [status, body] = served.get("/api/check?path=0/99");
  EXPECT_EQ(status, 400);
}

TEST(Explore, AnotherHostNameIsRefused) {
  Served served(configured(section4));
  const auto res = served.client().Get("/api/scenario", {{"Host", "example.com"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);
}

TEST(Explore, CheckFromTheInitialStateFindsTheCounterexampleCheckReports) {
  const Checked checked = check_section4("sync");
  Served served(configured(section4));
  const auto [status, body] = served.get("/api/check?path=0");
  ASSERT_EQ(status, 200) << body.dump();
  EXPECT_EQ(body["result"], "violated");
  EXPECT_EQ(body["property"], "stuck");
  EXPECT_EQ(body["path"], checked.path);
  EXPECT_EQ(body["from"], "0");
  EXPECT_EQ(body["scope"], "every reachable state");
  EXPECT_EQ(body["steps_from_here"], body["steps"]);
  EXPECT_EQ(body["time_limit"], 30);
}

/// The action path `path` cut after `steps` steps.
[[nodiscard]] std::string prefix(const std::string& path, std::size_t steps) {
  std::size_t end = 0;
  for (std::size_t i = 0; i <= steps; ++i) end = path.find('/', end + 1);
  return path.substr(0, end);
}

TEST(Explore, CheckFromHereSearchesFromTheStateShownAndExtendsItsPath) {
  // With the timed claims too: their history is part of the state, so a search from a
  // state halfway along a shortest counterexample finds one as short from there.
  for (const std::string semantics : {"sync", "async"}) {
    SCOPED_TRACE(semantics);
    config::RunSettings settings;
    settings.semantics = semantics;
    if (semantics == "sync") settings.properties = "safety,stuck,fact1,lemma1,theorem1";
    Served served(configured(section4, settings));
    const auto [status0, whole] = served.get("/api/check?path=0");
    ASSERT_EQ(whole["result"], "violated") << whole.dump();
    const std::string path = whole["path"];
    const std::size_t steps = whole["steps"], half = steps / 2;
    const std::string here = prefix(path, half);
    ASSERT_GT(half, 0u);
    const auto [status, body] = served.get("/api/check?path=" + here);
    ASSERT_EQ(status, 200) << body.dump();
    EXPECT_EQ(body["result"], "violated");
    EXPECT_EQ(body["property"], whole["property"]);
    EXPECT_EQ(body["from"], here);
    EXPECT_NE(body["scope"].get<std::string>().find("reachable from " + here + " (only those"),
              std::string::npos)
        << body["scope"];
    // The shown path is the path here, then a shortest counterexample from here.
    EXPECT_TRUE(body["path"].get<std::string>().starts_with(here + "/")) << body["path"];
    EXPECT_EQ(body["steps_from_here"], steps - half);
    EXPECT_EQ(body["steps"], steps);
    // The reduction is audited from the initial state only; from here the search is whole.
    EXPECT_EQ(body["reduction"], "none");
    // Fewer states than from the initial state: the search began here.
    EXPECT_LT(body["states"].get<std::uint64_t>(), whole["states"].get<std::uint64_t>());
    // The counterexample's last state fails the property, as the page shows it.
    const auto [s, last] = served.get("/api/state?path=" + body["path"].get<std::string>());
    bool fails = false;
    for (const json& p : last["properties"])
      fails = fails || (p["name"] == body["property"] && p["verdict"] == "fails");
    EXPECT_TRUE(fails) << last["properties"].dump();
  }
}

TEST(Explore, AHoldingCheckSaysSoWithItsStates) {
  config::RunSettings settings;
  settings.strategy = "priority";
  Served served(configured(section4, settings));
  const auto [status, body] = served.get("/api/check?path=0");
  ASSERT_EQ(status, 200) << body.dump();
  EXPECT_EQ(body["result"], "holds");
  EXPECT_EQ(body["scope"], "every reachable state");
  EXPECT_GT(body["states"].get<int>(), 0);
  EXPECT_FALSE(body.contains("path"));
}

TEST(Explore, AJsonTraceOpensAsItsActionPath) {
  for (const std::string semantics : {"sync", "async"}) {
    const Checked checked = check_section4(semantics);
    config::RunSettings settings;
    settings.semantics = semantics;
    ExploreSession session(configured(section4, settings), section4, 30);
    const auto path = session.path_of_trace(checked.trace);
    EXPECT_EQ(action_path_text(path), checked.path);
    session.set_start(path);
    EXPECT_EQ(session.scenario()["start"], checked.path);
    // Under the other semantics its steps are not the model's: refused, naming the step.
    config::RunSettings other;
    other.semantics = semantics == "sync" ? "async" : "sync";
    const ExploreSession wrong(configured(section4, other), section4, 30);
    try {
      (void)wrong.path_of_trace(checked.trace);
      ADD_FAILURE() << "a trace of another semantics opened";
    } catch (const BadPath& e) {
      EXPECT_NE(std::string(e.what()).find("step 1"), std::string::npos) << e.what();
    }
  }
}

TEST(Explore, ActionPathsParseAsTracesPrintThem) {
  EXPECT_EQ(parse_action_path("0/0/1"), (std::vector<std::uint32_t>{0, 0, 1}));
  EXPECT_EQ(parse_action_path(""), (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(action_path_text(std::vector<std::uint32_t>{0, 2, 10}), "0/2/10");
  for (const char* bad : {"0/", "/0", "a", "0/1x", "0/99999999999"})
    EXPECT_THROW((void)parse_action_path(bad), std::invalid_argument) << bad;
}

TEST(ExploreCommand, BadInputExitsTwoWithAMessage) {
  const auto missing = t::run({"explore", "no-such-file.toml", "--port", "0"});
  EXPECT_EQ(missing.exit, exit_usage);
  EXPECT_NE(missing.err.find("no-such-file.toml"), std::string::npos) << missing.err;
  const auto strategy = t::run({"explore", section4, "--strategy", "nope", "--port", "0"});
  EXPECT_EQ(strategy.exit, exit_usage);
  EXPECT_NE(strategy.err.find("--strategy"), std::string::npos) << strategy.err;
  const auto path = t::run({"explore", section4, "--path", "0/99", "--port", "0"});
  EXPECT_EQ(path.exit, exit_usage);
  EXPECT_NE(path.err.find("--path: action path '0/99'"), std::string::npos) << path.err;
  const auto trace = t::run({"explore", section4, "--trace", section4, "--port", "0"});
  EXPECT_EQ(trace.exit, exit_usage);
  EXPECT_NE(trace.err.find("not JSON"), std::string::npos) << trace.err;
}

TEST(ExploreCommand, PrintsItsAddressServesThePageAndStopsOnCtrlC) {
  const auto out = t::temp_dir() / "explore-out.txt";
  const int pid = t::start({"explore", section4, "--port", "0"}, out);
  std::smatch m;
  std::string text;
  for (int i = 0; i < 200 && !std::regex_search(text, m, std::regex(
                                 "explorer on http://127\\.0\\.0\\.1:([0-9]+)/\n"));
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    text = t::read_text(out);
  }
  ASSERT_FALSE(m.empty()) << text;
  httplib::Client client("127.0.0.1", std::stoi(m[1]));
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("check from here"), std::string::npos);
  // No CDN, no fetch from elsewhere: the only addresses in the page are the XML namespaces
  // of SVG and (in Fig. 1) XLink, which name and fetch nothing.
  const std::array<std::string, 2> namespaces = {"http://www.w3.org/2000/svg",
                                                 "http://www.w3.org/1999/xlink"};
  for (auto at = page->body.find("http"); at != std::string::npos;
       at = page->body.find("http", at + 1))
    EXPECT_TRUE(std::ranges::any_of(namespaces, [&](const std::string& ns) {
      return page->body.compare(at, ns.size(), ns) == 0;
    })) << page->body.substr(at, 40);
  EXPECT_EQ(t::signal_after(pid, SIGINT, 0), 0);
}

}  // namespace
}  // namespace sortcheck::cli
