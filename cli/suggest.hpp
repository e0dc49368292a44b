#pragma once
/// "Did you mean": the known name nearest a mistyped one.

#include <CLI/CLI.hpp>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace sortcheck::cli {

/// The name in `known` nearest `word` by edit distance, if it is near enough to be a typo
/// (at most a third of its length, and at least 1, edits away; "" otherwise).
[[nodiscard]] std::string nearest_name(std::string_view word, std::span<const std::string> known);

/// Writes CLI11's parse error `e` for `program`'s command line `args` (without argv[0]) to
/// `err`, naming the subcommand and, for a mistyped subcommand or option, the nearest one
/// ("did you mean"), with the help to read. Returns exit 2.
int report_parse_error(CLI::App& app, const CLI::ParseError& e, std::string_view program,
                       std::span<const std::string> args, std::ostream& err);

}  // namespace sortcheck::cli
