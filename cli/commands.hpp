#pragma once
/// The `check` and `replay` commands (cli.md). Each returns the process exit status.

#include <cstdint>
#include <iosfwd>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/object_sorting_model.hpp"
#include "model/readings.hpp"
#include "model/strategies/strategy_set.hpp"

namespace sortcheck::cli {

/// Exit statuses of cli.md. Anything else is a bug.
enum ExitCode : int { exit_holds = 0, exit_violated = 1, exit_usage = 2, exit_incomplete = 3 };

/// Bad usage: reported with exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- shared by the commands; each throws UsageError ----
[[nodiscard]] std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
/// The registry's set called `name`, else one of `extra`'s.
[[nodiscard]] model::StrategyTable strategy_named(const std::string& name,
                                                  std::span<const model::StrategyTable> extra = {});
[[nodiscard]] model::Semantics semantics_named(const std::string& name);
/// The reading a run is under: the file's [variants], then `--detection`, then each
/// `--variant KEY=VALUE` in order; notes on `err` a reading meant for another set.
[[nodiscard]] model::Readings readings_for(const model::Readings& file,
                                           const std::string& detection,
                                           const std::vector<std::string>& variants,
                                           const model::StrategyTable& strategy, std::ostream& err);
/// "defaults" or the readings that differ from them, for summaries.
[[nodiscard]] std::string readings_text(const model::Readings& r);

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
  std::string reduce;  ///< none|por; "" = por where it preserves every selected property.
  bool audit = false;  ///< Also run unreduced and compare verdicts.
  std::uint64_t max_states = 0;
  double time_limit = 0;
  std::uint64_t memory_limit_mb = 0;
  int inbox_capacity = 0;  ///< 0 = the scenario's, or the default.
  std::string trace_file;  ///< "" = stdout.
  std::string trace_json_file;
  std::string graph_file;  ///< "" = none; else the explored graph as DOT (small spaces).
  std::string msc_file;    ///< "" = none; else the reported run as a message-sequence chart.
  std::string html_file;   ///< "" = none; else the reported run in a self-contained viewer.
  bool json = false;
  bool witness = false;  ///< On holds, print a shortest run that finishes the task.
  bool progress = true;
};

[[nodiscard]] int run_check(const CheckRequest& request, std::ostream& out, std::ostream& err);
/// `sortcheck variants`: every variant with its values (default first), where it applies,
/// the passage it reads and what each value means.
[[nodiscard]] int run_variants(std::ostream& out);
/// `extra` adds strategy sets to the registry's, by name (tests replay sets broken on purpose).
/// `under`, if set, replays the trace's schedule under that strategy set instead and says
/// where it diverges and whether the violation survives (exit 0 only if it does).
[[nodiscard]] int run_replay(const std::string& trace_json, std::ostream& out, std::ostream& err,
                             std::span<const model::StrategyTable> extra = {},
                             const std::string& under = "");

}  // namespace sortcheck::cli
