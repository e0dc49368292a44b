#pragma once
/// The `check` and `replay` commands (cli.md). Each returns the process exit status.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "checker/options.hpp"
#include "cli/execute.hpp"
#include "cli/files.hpp"
#include "config/run_config.hpp"
#include "model/strategies/strategy_set.hpp"

namespace sortcheck::cli {

/// Exit statuses of cli.md, and `exit_internal`: an exception inside sortcheck (a defect of
/// ours, never the user's input and never a verdict). Anything else is a bug too.
enum ExitCode : int {
  exit_holds = 0,
  exit_violated = 1,
  /// replay: the trace does not show what it claims (under --strategy: the counterexample
  /// does not carry over). The code is 1, as cli.md's contract for replay says.
  exit_replay_differs = 1,
  exit_usage = 2,
  exit_incomplete = 3,
  exit_internal = 4
};

/// Bad usage or a setting that cannot be used: reported with exit 2.
using UsageError = config::ConfigError;

/// Runs a command's `body` as every command's entry does: bad input (a scenario that does not
/// load, a setting that cannot be used, a checkpoint that does not fit) is exit 2 with its
/// message; memory run out outside a search, exit 3; any other exception is sortcheck's own
/// defect, an internal error, exit 4: never bad input and never a verdict.
[[nodiscard]] int guarded_command(std::ostream& err, const std::function<int()>& body);

struct CheckRequest {
  std::string scenario;
  /// Strategy ("all": one table comparing every set), semantics, readings, properties,
  /// bounds. One worker thread by default: on a 2-core machine the parallel search does not
  /// yet pay (docs/cli-extensions.md).
  config::RunSettings run;
  bool audit = false;  ///< Also run unreduced and compare verdicts.
  /// Save the search here periodically and when a bound or an interrupt stops it; go on
  /// from `resume_file` (docs/cli-extensions.md "Checkpoints"). One thread.
  std::string checkpoint_file, resume_file;
  double checkpoint_seconds = 60;
  std::string trace_file;  ///< "" = stdout.
  std::string trace_json_file;
  std::string graph_file;  ///< "" = none; else the explored graph as DOT (small spaces).
  std::string msc_file;    ///< "" = none; else the reported run as a message-sequence chart.
  std::string html_file;   ///< "" = none; else the reported run in a self-contained viewer.
  bool json = false;
  bool witness = false;  ///< On holds, print a shortest run that finishes the task.
  bool progress = true;
  std::string progress_label;  ///< Names the run on the progress line (--strategy all: the set).
  Explorer explorer;           ///< Empty: `checker::explore`.
};

[[nodiscard]] int run_check(const CheckRequest& request, std::ostream& out, std::ostream& err);
/// `sortcheck variants`: every variant with its values (default first), where it applies,
/// the passage it reads and what each value means.
[[nodiscard]] int run_variants(std::ostream& out);
/// `extra` adds strategy sets to the registry's, by name (tests replay sets broken on purpose).
/// `under`, if set, replays the trace's schedule under that strategy set instead and says
/// where it diverges and whether the violation survives (exit 0 only if it does).
/// `msc_file`, `html_file`, if set, draw the replayed run as `check --msc`, `--html` do, so
/// any JSON trace (from check, simulate, sortcheck-mpi, replay --strategy or the C++ API)
/// can be drawn.
struct ReplayDrawings {
  std::string msc_file;
  std::string html_file;
};
[[nodiscard]] int run_replay(const std::string& trace_json, std::ostream& out, std::ostream& err,
                             std::span<const model::StrategyTable> extra = {},
                             const std::string& under = "", const ReplayDrawings& draw = {});

}  // namespace sortcheck::cli
