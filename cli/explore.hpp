#pragma once
/// `sortcheck explore`: a local web explorer of one scenario's state space, served on
/// 127.0.0.1 only (docs/cli-extensions.md "sortcheck explore"). A state is named by its
/// action path from the initial state, the one the readable trace prints
/// (`action path: 0/0/1`); the page and the JSON API take it as `path`. The model is the
/// one `check` explores (config::configure, RunConfig::build), and the labels, the state
/// and the verdicts are the trace's own functions (cli/trace.hpp, properties::fails_at).

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cli/trace.hpp"
#include "config/run_config.hpp"

namespace httplib {
class Server;
}

namespace sortcheck::cli {

struct ExploreRequest {
  std::string scenario;
  config::RunSettings run;  ///< Strategy, semantics, latency, readings, properties.
  std::string trace_file;   ///< A JSON trace (check --trace-json) to open as a path.
  std::string path;         ///< An action path to open ("" = the initial state).
  int port = 8642;          ///< 0: any free port, printed.
  double check_seconds = 30;  ///< "check" runs at most this long.
};

/// An action path the model does not have, or that does not parse: HTTP 400, exit 2.
struct BadPath : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};
/// A check is already running: HTTP 409.
struct CheckBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What the explorer shows, without the server: each route's answer.
class ExploreSession {
 public:
  ExploreSession(config::RunConfig config, std::string scenario_file, double check_seconds);

  /// GET /api/scenario: the area, the subareas, the objects and their destinations, the
  /// configuration, the properties and the path the page opens at.
  [[nodiscard]] nlohmann::json scenario() const;
  /// GET /api/state?path=P: the world at P, every enabled action (its index, its label in
  /// the trace's words, the step it makes and the decisions in it), and each selected
  /// property's verdict there. Throws BadPath.
  [[nodiscard]] nlohmann::json state(std::string_view path) const;
  /// GET|POST /api/check?path=P: the command's properties checked by breadth-first search
  /// from the state at P within `check_seconds`: the verdict, which is about the states
  /// reachable from P only (`from`, `scope`), the states, and a shortest counterexample from
  /// P as a path from the initial state (P's, then its own `steps_from_here`). Throws
  /// BadPath, CheckBusy.
  [[nodiscard]] nlohmann::json check(std::string_view path) const;

  /// The action path of a JSON trace's steps (check --trace-json, replay's input): each
  /// step's action found among the enabled ones. Throws BadPath naming the step.
  [[nodiscard]] std::vector<std::uint32_t> path_of_trace(const nlohmann::json& trace) const;
  /// The indices of `path`, checked against the model. Throws BadPath.
  [[nodiscard]] std::vector<std::uint32_t> indices(std::string_view path) const;
  /// Where the page opens when its URL names no path.
  void set_start(std::vector<std::uint32_t> start) { start_ = std::move(start); }

 private:
  [[nodiscard]] Path replay(const std::vector<std::uint32_t>& indices) const;

  config::RunConfig config_;
  Model model_;
  std::string scenario_file_;
  double check_seconds_;
  std::vector<std::uint32_t> start_{0};
  mutable std::mutex checking_;
};

/// The session served over HTTP on 127.0.0.1: the page at `/`, the API under `/api/`.
class ExploreServer {
 public:
  explicit ExploreServer(const ExploreSession& session);
  ~ExploreServer();
  ExploreServer(const ExploreServer&) = delete;
  ExploreServer& operator=(const ExploreServer&) = delete;
  /// Binds 127.0.0.1:port (0: a free port); returns the port, or -1 if it cannot.
  [[nodiscard]] int bind(int port);
  /// Serves until stop(); false if it could not.
  bool listen();
  /// Safe from a signal handler: shuts the listening socket.
  void stop();

 private:
  std::unique_ptr<httplib::Server> server_;
  int port_ = -1;
};

/// The page: HTML, CSS and script, no network (cli/explore_page.cpp).
[[nodiscard]] const std::string& explore_page();

/// `sortcheck explore`: serves until SIGINT or SIGTERM; exit 0, or 2 for bad input.
[[nodiscard]] int run_explore(const ExploreRequest& request, std::ostream& out,
                              std::ostream& err);

}  // namespace sortcheck::cli
