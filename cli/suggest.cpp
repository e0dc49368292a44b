#include "cli/suggest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace sortcheck::cli {

namespace {

/// Levenshtein distance, one row at a time.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string nearest_name(std::string_view word, std::span<const std::string> known) {
  const std::size_t allowed = std::max<std::size_t>(1, word.size() / 3);
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const std::string& name : known)
    if (const std::size_t d = edit_distance(word, name); d < best_distance) {
      best = name;
      best_distance = d;
    }
  return best;
}

int report_parse_error(CLI::App& app, const CLI::ParseError& e, std::string_view program,
                       std::span<const std::string> args, std::ostream& err) {
  std::vector<std::string> commands, shown;  // Only those `--help` lists are suggested.
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
    if (!sub->get_group().empty()) shown.push_back(sub->get_name());
  }
  // A first word that is no command: CLI11 says only "A subcommand is required".
  if (!args.empty() && !args.front().starts_with("-") &&
      std::find(commands.begin(), commands.end(), args.front()) == commands.end()) {
    const std::string near = nearest_name(args.front(), shown);
    err << fmt::format("{}: unknown command '{}'{}\nrun '{} --help' for the commands\n", program,
                       args.front(), near.empty() ? "" : fmt::format("; did you mean '{}'?", near),
                       program);
    return 2;
  }
  CLI::App* sub = nullptr;
  for (CLI::App* s : app.get_subcommands([](CLI::App*) { return true; }))
    if (s->parsed()) sub = s;
  const std::string where =
      sub == nullptr ? std::string(program) : fmt::format("{} {}", program, sub->get_name());
  err << fmt::format("{}: {}\n", program, e.what());
  if (sub != nullptr) {
    std::vector<std::string> options;
    for (const CLI::Option* o : sub->get_options())
      for (const std::string& name : o->get_lnames()) options.push_back("--" + name);
    for (const std::string& extra : sub->remaining()) {
      if (!extra.starts_with("--")) continue;
      const std::string word = extra.substr(0, extra.find('='));
      if (const std::string near = nearest_name(word, options); !near.empty())
        err << fmt::format("unknown option '{}': did you mean '{}'?\n", word, near);
    }
  }
  err << fmt::format("run '{} --help' for usage\n", where);
  return 2;
}

}  // namespace sortcheck::cli
