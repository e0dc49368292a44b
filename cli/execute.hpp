#pragma once
/// The run library: one check from its configuration to its verdict and its reported run,
/// in one pass (docs/architecture.md). `check`, `--strategy all`, `sortcheck-mpi` and the
/// C++ API (cli/api.hpp) all run through `execute`; what they add is their own input and
/// output: arguments, files, the summary.

#include <cstdio>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>

#include "checker/bounds.hpp"
#include "checker/options.hpp"
#include "cli/trace.hpp"
#include "config/run_config.hpp"

namespace sortcheck::cli {

/// The search `execute` runs on a built model: `checker::explore` unless the caller gives
/// another (the distributed search of `sortcheck-mpi`).
using Explorer = std::function<checker::CheckResult(
    const model::ObjectSortingModel&, std::span<const properties::Property>,
    const checker::CheckOptions&)>;

/// `--audit`'s answer: the same search unreduced, its verdict against the reduced one's.
enum class Audit { NotRun, Agrees, Disagrees, Inconclusive };
[[nodiscard]] constexpr const char* audit_name(Audit a) {
  switch (a) {
    case Audit::NotRun: return "";
    case Audit::Agrees: return "agrees";
    case Audit::Disagrees: return "disagrees";
    case Audit::Inconclusive: return "inconclusive";
  }
  return "";
}

/// What `execute` does besides the search `config.search` describes.
struct ExecuteOptions {
  bool audit = false;             ///< Also search unreduced and compare (docs/reduction.md).
  std::FILE* progress = nullptr;  ///< The progress line's sink; null: none.
  checker::Graph* graph = nullptr;
  Explorer explorer;  ///< Empty: checker::explore.
  /// The bounds count from here (the process's start, for `check`); unset: `execute`'s.
  std::optional<checker::Clock::time_point> origin;
  /// The search's options after `config.search`: checkpoints, one thread for the graph.
  std::function<void(checker::CheckOptions&)> adjust;
  /// Without a violation, also build the shortest finishing run (`check`'s witness, its
  /// chart); a sweep needs only its counterexamples confirmed.
  bool finishing_run = true;
};

/// What one check found.
struct Execution {
  checker::CheckResult result;
  checker::CheckOptions options;  ///< As the search ran.
  /// The reported run, executed once with its logs and confirmed: the counterexample, else
  /// a shortest finishing run; after an internal error, the run to the state whose
  /// expansion raised it. Unset if there is none, or if a bound passed while it was built.
  std::optional<RecordedRun> run;
  /// The bound that stopped the building of the run, if one did (Bound::None otherwise).
  checker::Bound run_bound = checker::Bound::None;
  Audit audit = Audit::NotRun;
  std::string audit_detail;   ///< The unreduced search's verdict and states.
  bool audit_failed = false;  ///< The unreduced search ended on an internal error.
  [[nodiscard]] bool violated() const { return result.verdict == checker::Verdict::Violated; }
  [[nodiscard]] bool failed_inside() const {
    return result.stop == checker::Stop::InternalError;
  }
  /// The action indices of the reported run (see `run`), empty if none.
  [[nodiscard]] const std::vector<std::uint32_t>& indices() const {
    return violated() || failed_inside() ? result.path : result.end_path;
  }
  /// The search whose run a trace shows: "bfs", "dfs", or "race" (the race's depth-first
  /// worker, not known to be the shortest).
  [[nodiscard]] std::string search_name() const;
};

/// Searches `m` as `config` says, audits if asked, then replays, records and confirms the
/// reported run within the same bounds. Notes for the user (an audit that disagrees, an
/// internal error of the audit) go to `err`. Throws std::logic_error if an explored run
/// does not replay or a counterexample does not violate its property: a defect, never a
/// verdict.
[[nodiscard]] Execution execute(const model::ObjectSortingModel& m,
                                const config::RunConfig& config, const ExecuteOptions& options,
                                std::ostream& err);

}  // namespace sortcheck::cli
