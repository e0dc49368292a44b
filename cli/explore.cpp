#include "cli/explore.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <fstream>
#include <ostream>
#include <sstream>

#include "checker/bounds.hpp"
#include "checker/path.hpp"
#include "cli/commands.hpp"
#include "cli/execute.hpp"
#include "config/scenario_file.hpp"
#include "model/format.hpp"
#include "properties/catalogue.hpp"
#include "properties/deadlock.hpp"

namespace sortcheck::cli {

namespace {

using nlohmann::json;

/// "0/0/1", cut for a message.
[[nodiscard]] std::string shown(std::string_view path) {
  return path.size() > 60 ? std::string(path.substr(0, 57)) + "..." : std::string(path);
}

/// The model a configuration builds; a scenario the model refuses is the user's input.
[[nodiscard]] Model build_model(const config::RunConfig& c, const std::string& file) {
  try {
    return c.build();
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: {}", file, e.what()));
  }
}

}  // namespace

ExploreSession::ExploreSession(config::RunConfig config, std::string scenario_file,
                               double check_seconds)
    : config_(std::move(config)),
      model_(build_model(config_, scenario_file)),
      scenario_file_(std::move(scenario_file)),
      check_seconds_(check_seconds) {}

Path ExploreSession::replay(const std::vector<std::uint32_t>& indices) const {
  std::string why;
  auto path = checker::replay_indices(model_, indices, &why);
  if (!path)
    throw BadPath(fmt::format("action path '{}': {}", shown(action_path_text(indices)), why));
  return std::move(*path);
}

std::vector<std::uint32_t> ExploreSession::indices(std::string_view path) const {
  std::vector<std::uint32_t> out;
  try {
    out = parse_action_path(path);
  } catch (const std::invalid_argument& e) {
    throw BadPath(e.what());
  }
  (void)replay(out);
  return out;
}

json ExploreSession::scenario() const {
  json j = scenario_json(model_);
  j["file"] = scenario_file_;
  j["strategy"] = model_.strategies().name;
  j["semantics"] = model::semantics_name(model_.options().semantics);
  j["latency"] = model_.options().latency;
  j["readings"] = config::readings_text(model_.options().readings);
  j["properties"] = config_.selection.groups;
  j["check_seconds"] = check_seconds_;
  j["start"] = action_path_text(start_);
  return j;
}

json ExploreSession::state(std::string_view at) const {
  std::vector<std::uint32_t> idx;
  try {
    idx = parse_action_path(at);
  } catch (const std::invalid_argument& e) {
    throw BadPath(e.what());
  }
  const Path path = replay(idx);  // Throws BadPath.
  const model::WorldState& s = path.states.back();
  json j = {{"path", action_path_text(idx)}, {"depth", path.actions.size()}};
  j["world"] = state_json(model_, s);
  std::string text;
  for (std::size_t a = 0; a < s.agents.size(); ++a)
    text += model::agent_text(model_, s, static_cast<model::AgentId>(a)) + "\n";
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    text += model::object_text(model_, s, static_cast<model::ObjectId>(o)) + "\n";
  j["text"] = text;
  model::StepLog log;
  if (!path.actions.empty()) {
    const auto& before = path.states[path.states.size() - 2];
    (void)model_.next_state_logged(before, path.actions.back(), log);
    j["last"] = {{"text", model::action_text(model_, before, path.actions.back())},
                 {"step", step_text(before, s, log)}};
  }
  std::vector<model::Action> actions;
  model_.actions(s, actions);
  json list = json::array();
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const model::WorldState next = model_.next_state_logged(s, actions[i], log);
    list.push_back({{"index", i},
                    {"text", model::action_text(model_, s, actions[i])},
                    {"step", step_text(s, next, log)},
                    {"notes", decision_notes(log)},
                    {"unchanged", next == s}});
  }
  j["actions"] = list;
  json verdicts = json::array();
  for (const auto& p : config_.selection.properties) {
    const auto fails = properties::fails_at(model_, p, s);
    verdicts.push_back({{"name", std::string(p.name)},
                        {"group", std::string(properties::group_of(p.name))},
                        {"cite", std::string(p.cite)},
                        {"verdict", !fails ? "not judged at one state" : *fails ? "fails" : "holds"}});
  }
  j["properties"] = verdicts;
  j["finished"] = !properties::task_unfinished(s);
  j["deadlock"] = properties::is_paper_deadlock(s);
  j["wait_for"] = wait_for_summary(model_, s);
  if (properties::is_paper_deadlock(s)) j["persistence"] = deadlock_persistence(model_, s);
  return j;
}

json ExploreSession::check(std::string_view text) const {
  const std::vector<std::uint32_t> here = indices(text);
  std::unique_lock lock(checking_, std::try_to_lock);
  if (!lock.owns_lock()) throw CheckBusy("a check is already running; try again when it ends");
  config::RunConfig c = config_;
  c.search.order = checker::SearchOrder::Bfs;  // Its counterexample is a shortest from here.
  c.search.threads = 1;
  c.search.race_seconds = 0;
  if (c.search.time_limit_seconds <= 0 || c.search.time_limit_seconds > check_seconds_)
    c.search.time_limit_seconds = check_seconds_;
  // The search starts at this state, its monitors included: what it judges is the states
  // reachable from here, each as it is on a run through here; nothing off that is checked.
  const Model from = model_.starting_at(replay(here).states.back());
  const bool initial = here.size() == 1;
  // The partial-order reduction is audited from the initial state only (docs/reduction.md
  // "Audit"), so a search from elsewhere is unreduced.
  if (!initial) c.search.reduce = checker::Reduction::None;
  std::ostringstream notes;
  const Execution e = execute(from, c, {.finishing_run = false}, notes);
  const auto& r = e.result;
  const std::string at = action_path_text(here);
  json j = {{"result", checker::verdict_name(r.verdict)},
            {"from", at},
            {"scope", initial ? "every reachable state"
                              : "every state reachable from " + at +
                                    " (only those: states off every run through it are not "
                                    "searched)"},
            {"time_limit", c.search.time_limit_seconds},
            {"states", r.stats.states},
            {"transitions", r.stats.transitions},
            {"seconds", r.stats.seconds},
            {"checked", c.selection.groups},
            {"reduction", checker::reduction_name(e.options.reduce)}};
  if (!notes.str().empty()) j["notes"] = notes.str();
  if (r.verdict == checker::Verdict::Incomplete) j["bound"] = checker::stop_name(r.stop);
  // A whole-graph property's detail counts its steps from where the search began.
  if (!r.detail.empty())
    j["detail"] = initial ? r.detail : fmt::format("{} (steps counted from {})", r.detail, at);
  if (e.violated()) {
    // The counterexample from here (its first index is the search's one initial state),
    // after the path that led here: a path from the initial state the page can show.
    std::vector<std::uint32_t> path = here;
    path.insert(path.end(), r.path.begin() + 1, r.path.end());
    j["property"] = r.property;
    j["path"] = action_path_text(path);
    j["steps"] = path.size() - 1;
    j["steps_from_here"] = r.path.size() - 1;
  }
  return j;
}

std::vector<std::uint32_t> ExploreSession::path_of_trace(const json& trace) const {
  const auto recorded = [&](const char* key) {
    return trace.contains(key) && trace[key].is_string() ? trace[key].get<std::string>()
                                                         : std::string("?");
  };
  const std::string under =
      fmt::format("the trace was recorded under strategy {}, semantics {}; the explorer runs "
                  "strategy {}, semantics {}",
                  recorded("strategy"), recorded("semantics"), model_.strategies().name,
                  model::semantics_name(model_.options().semantics));
  try {
    const json& initial = trace_field(trace, "initial", json::value_t::object, "trace");
    std::vector<std::uint32_t> out{trace_small(initial, "index", "initial")};
    Path path = replay(out);
    std::vector<model::Action> actions;
    const json& steps = trace_field(trace, "steps", json::value_t::array, "trace");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string where = fmt::format("step {}", i + 1);
      const model::Action a =
          trace_action(trace_field(steps[i], "action", json::value_t::object, where), where);
      actions.clear();
      model_.actions(path.states.back(), actions);
      const auto it = std::find(actions.begin(), actions.end(), a);
      if (it == actions.end())
        throw BadPath(fmt::format("{}: '{}' is not enabled here ({})", where,
                                  model::action_text(model_, path.states.back(), a), under));
      out.push_back(static_cast<std::uint32_t>(it - actions.begin()));
      path.states.push_back(model_.next_state(path.states.back(), a));
    }
    return out;
  } catch (const MalformedTrace& e) {
    throw BadPath(std::string("malformed trace: ") + e.what());
  }
}

namespace {

/// The JSON error body of a refused request.
void refuse(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(json{{"error", message}}.dump(), "application/json");
}

/// Answers with `answer()`'s JSON, or the error it raised as its status.
template <class F>
void answer(httplib::Response& res, F&& answer) {
  try {
    res.set_content(answer().dump(), "application/json");
  } catch (const BadPath& e) {
    refuse(res, 400, e.what());
  } catch (const CheckBusy& e) {
    refuse(res, 409, e.what());
  } catch (const std::exception& e) {  // A defect of sortcheck, never the request's.
    refuse(res, 500, std::string("internal error: ") + e.what());
  }
}

}  // namespace

ExploreServer::ExploreServer(const ExploreSession& session)
    : server_(std::make_unique<httplib::Server>()) {
  auto& s = *server_;
  // Only pages of this origin: a request named for another host (DNS rebinding) is refused.
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const std::string host = req.get_header_value("Host");
    const std::string port = std::to_string(port_);
    if (host == "127.0.0.1:" + port || host == "localhost:" + port)
      return httplib::Server::HandlerResponse::Unhandled;
    refuse(res, 403, "only http://127.0.0.1:" + port + "/ is served");
    return httplib::Server::HandlerResponse::Handled;
  });
  s.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(explore_page(), "text/html; charset=utf-8");
  });
  s.Get("/api/scenario", [&session](const httplib::Request&, httplib::Response& res) {
    answer(res, [&] { return session.scenario(); });
  });
  s.Get("/api/state", [&session](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { return session.state(req.get_param_value("path")); });
  });
  const auto check = [&session](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { return session.check(req.get_param_value("path")); });
  };
  s.Get("/api/check", check);
  s.Post("/api/check", check);
}

ExploreServer::~ExploreServer() = default;

int ExploreServer::bind(int port) {
  static constexpr const char* host = "127.0.0.1";  // Never another interface.
  if (port == 0)
    port_ = server_->bind_to_any_port(host);
  else
    port_ = server_->bind_to_port(host, port) ? port : -1;
  return port_;
}

bool ExploreServer::listen() { return server_->listen_after_bind(); }

void ExploreServer::stop() { server_->stop(); }

namespace {

std::atomic<ExploreServer*> serving{nullptr};

extern "C" void stop_serving(int) {
  checker::request_stop();  // A check running stops too (its bound: interrupted).
  if (ExploreServer* s = serving.load()) s->stop();
}

[[nodiscard]] int explore(const ExploreRequest& req, std::ostream& out, std::ostream& err) {
  const std::string text = read_file(req.scenario);
  config::RunConfig c = config::configure(config::parse_scenario(text, req.scenario), req.run);
  for (const auto& note : c.notes) err << "note: " << note << "\n";
  ExploreSession session(std::move(c), req.scenario, req.check_seconds);
  try {
    if (!req.trace_file.empty()) {
      json trace;
      try {
        trace = json::parse(read_file(req.trace_file));
      } catch (const json::parse_error& e) {
        throw UsageError(fmt::format("{}: not JSON: {}", req.trace_file, e.what()));
      }
      session.set_start(session.path_of_trace(trace));
    }
    if (!req.path.empty()) session.set_start(session.indices(req.path));
  } catch (const BadPath& e) {
    throw UsageError(
        fmt::format("{}: {}", req.path.empty() ? req.trace_file : "--path", e.what()));
  }
  ExploreServer server(session);
  const int port = server.bind(req.port);
  if (port < 0) throw UsageError(fmt::format("--port: cannot listen on 127.0.0.1:{}", req.port));
  out << fmt::format("explorer on http://127.0.0.1:{}/\n", port);
  const std::string start = session.scenario()["start"];
  if (start != "0") out << fmt::format("opens at http://127.0.0.1:{}/#path={}\n", port, start);
  out << std::flush;
  struct sigaction action {}, old_int {}, old_term {};
  action.sa_handler = stop_serving;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // A second signal: the default action.
  serving = &server;
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  // A signal before the loop begins finds no loop to stop: it is seen here instead.
  const bool served = checker::interrupted() || server.listen();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  serving = nullptr;
  if (!served && !checker::interrupted())
    throw UsageError(fmt::format("--port: cannot serve on 127.0.0.1:{}", port));
  err << "explorer stopped\n";
  return exit_holds;
}

}  // namespace

int run_explore(const ExploreRequest& request, std::ostream& out, std::ostream& err) {
  return guarded_command(err, [&] { return explore(request, out, err); });
}

}  // namespace sortcheck::cli
