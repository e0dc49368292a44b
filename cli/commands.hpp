#pragma once
/// The `check` and `replay` commands (cli.md). Each returns the process exit status.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace sortcheck::cli {

/// Exit statuses of cli.md. Anything else is a bug.
enum ExitCode : int { exit_holds = 0, exit_violated = 1, exit_usage = 2, exit_incomplete = 3 };

struct CheckRequest {
  std::string scenario;
  std::string strategy = "base";
  std::string semantics = "sync";
  int latency = 1;
  std::string detection = "timeout";  ///< `detection` set: timeout|probe (Lin & Hsu §4.1).
  /// KEY=VALUE readings (model/readings.hpp), applied over the scenario's [variants].
  std::vector<std::string> variants;
  /// A permanent deadlock (stuck) by default; the paper's configuration is `deadlock`.
  std::string properties = "safety,stuck";
  std::string search = "bfs";
  /// Worker threads; 0 = all cores. 1 by default: on this 2-core machine the parallel
  /// search does not yet pay (docs/cli-extensions.md).
  unsigned threads = 1;
  std::string reduce;    ///< none|por; "" = por where it preserves every selected property.
  bool audit = false;    ///< Also run unreduced and compare verdicts.
  std::uint64_t max_states = 0;
  double time_limit = 0;
  std::uint64_t memory_limit_mb = 0;
  int inbox_capacity = 0;  ///< 0 = the scenario's, or the default.
  std::string trace_file;  ///< "" = stdout.
  std::string trace_json_file;
  std::string graph_file;  ///< "" = none; else the explored graph as DOT (small spaces).
  bool json = false;
  bool witness = false;  ///< On holds, print a shortest run that finishes the task.
  bool progress = true;
};

[[nodiscard]] int run_check(const CheckRequest& request, std::ostream& out, std::ostream& err);
/// `sortcheck variants`: every variant with its values (default first), where it applies,
/// the passage it reads and what each value means.
[[nodiscard]] int run_variants(std::ostream& out);
[[nodiscard]] int run_replay(const std::string& trace_json, std::ostream& out, std::ostream& err);

}  // namespace sortcheck::cli
