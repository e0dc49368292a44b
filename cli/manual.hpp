#pragma once
/// The man pages and the bash completion, written from the CLI11 parsers themselves, so that
/// neither can drift from `--help`. The build runs the hidden `sortcheck help-export`.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace sortcheck::cli {

/// What a man page says beyond its parser: the program, and its sections in prose (roff).
struct ManPageProse {
  std::string program;      ///< "sortcheck"
  std::string description;  ///< DESCRIPTION, before the parser's commands and options.
  std::string files;        ///< FILES
  std::string see_also;     ///< SEE ALSO
};

/// Writes `app`'s man page, section 1 (roff): its commands with their positionals and options
/// (descriptions, values, defaults), the exit statuses of its footers, and `prose`.
void write_man_page(const CLI::App& app, const ManPageProse& prose, std::ostream& out);

/// Writes a bash completion for `app` as `program`: its commands, each command's options,
/// an enumerated option's values, and file names where a positional or a path is expected.
void write_bash_completion(const CLI::App& app, const std::string& program, std::ostream& out);

/// Adds the hidden `help-export man|mpi-man|bash-completion` to `app`, its choice in `what`.
CLI::App* add_help_export_command(CLI::App& app, std::string& what);

/// Writes what `help-export` asked for: sortcheck's man page, sortcheck-mpi's, or the
/// completion. Returns the exit status.
[[nodiscard]] int run_help_export(const CLI::App& app, const std::string& what, std::ostream& out);

}  // namespace sortcheck::cli
