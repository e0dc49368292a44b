#pragma once
/// The `check` subcommand's command line (cli.md), shared by `sortcheck` and the
/// distributed `sortcheck-mpi`, so that both take the same options.

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "cli/commands.hpp"

namespace sortcheck::cli {

/// The exit statuses, as `--help` prints them.
inline constexpr const char* exit_status_text =
    "Exit status: 0 every checked property holds (simulate: no run violated one); 1 a property "
    "is violated, the trace is printed; 2 bad usage or an invalid file, the message names the "
    "file and line; 3 a bound stopped the search first (incomplete, never holds); 4 an internal "
    "error (an exception inside sortcheck: a defect of ours, reported with its message).";

/// What `--property` takes, for every command's help.
inline constexpr const char* property_help =
    "comma list of safety,deadlock,stuck,termination,fact1,lemma1,theorem1,theorem2, or all; "
    "without safety, its integrity rules (channel bound, protocol consistency) are still "
    "checked, shown as 'integrity'";

/// replay's exit statuses, which answer "does the trace show what it claims?".
inline constexpr const char* replay_exit_status_text =
    "Exit status: 0 the trace replays and shows its recorded verdict (with --strategy: the "
    "schedule replays under that set and its final state still violates the property: the "
    "counterexample carries over); 1 it does not (a step is illegal or a recorded state "
    "differs; with --strategy: the schedule diverges or the final state no longer violates "
    "the property); 2 bad usage or a file that is not a JSON trace; 4 an internal error.";

/// `--reduce`'s values, for CLI11's CheckedTransformer (check and sweep).
[[nodiscard]] const std::map<std::string, checker::Reduction>& reduction_names();

/// The options that choose the model, as `check` takes them, on `cmd`, filling `run`:
/// `--strategy` (with `all` when `all_sets`), `--semantics`, `--latency` and `--variant`.
/// `explore` takes the same, one set at a time.
void add_model_options(CLI::App& cmd, config::RunSettings& run, bool all_sets);

/// Adds `check` to `app`, its options filling `req`; `--quiet` sets `quiet`.
CLI::App* add_check_command(CLI::App& app, CheckRequest& req, bool& quiet);

/// sortcheck-mpi's command line in `app`: `check` alone, with its version and exit statuses
/// (cli/mpi_main.cpp; sortcheck writes its man page, cli/manual.hpp).
void describe_mpi_command_line(CLI::App& app, CheckRequest& req, bool& quiet);

}  // namespace sortcheck::cli
