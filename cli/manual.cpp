#include "cli/manual.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/check_command.hpp"

namespace sortcheck::cli {

namespace {

/// What an option takes, read from its CLI11 type name ("TEXT:{sync,async}",
/// "INT:INT in [1 - 255]", "ENUM:value in {none->0,por->1} OR {0,1}", "TEXT:FILE").
struct Takes {
  bool value = false;                ///< A flag takes none.
  std::string type;                  ///< "TEXT", "INT", ...
  std::vector<std::string> choices;  ///< The first set of values its validators name.
  std::string constraint;            ///< Otherwise the validators' text: "INT in [1 - 255]".
  bool repeated = false;
};

[[nodiscard]] Takes takes(const CLI::Option& opt) {
  Takes t;
  t.value = opt.get_items_expected_max() > 0;
  t.repeated = opt.get_items_expected_max() > 1;
  const std::string full = opt.get_type_name();
  const auto colon = full.find(':');
  t.type = full.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : full.substr(colon + 1);
  const auto open = rest.find('{');
  if (open == std::string::npos) {
    t.constraint = rest;
    return t;
  }
  const std::string set = rest.substr(open + 1, rest.find('}', open) - open - 1);
  for (std::size_t begin = 0; begin <= set.size();) {
    const auto comma = std::min(set.find(',', begin), set.size());
    const std::string item = set.substr(begin, comma - begin);
    t.choices.push_back(item.substr(0, item.find("->")));  // A transformer's "name->value".
    begin = comma + 1;
  }
  return t;
}

[[nodiscard]] std::string joined(const std::vector<std::string>& words, std::string_view sep) {
  return fmt::format("{}", fmt::join(words, sep));
}

[[nodiscard]] bool visible(const CLI::Option* opt) { return !opt->get_group().empty(); }

[[nodiscard]] std::vector<const CLI::App*> commands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* sub) { return !sub->get_group().empty(); });
}

[[nodiscard]] std::vector<const CLI::Option*> positionals(const CLI::App& app) {
  return app.get_options([](const CLI::Option* o) { return visible(o) && o->get_positional(); });
}

[[nodiscard]] std::vector<const CLI::Option*> named_options(const CLI::App& app) {
  return app.get_options([](const CLI::Option* o) { return visible(o) && !o->get_positional(); });
}

/// An option's names as the shell spells them: -h, --help.
[[nodiscard]] std::vector<std::string> spellings(const CLI::Option& opt) {
  std::vector<std::string> names;
  for (const auto& s : opt.get_snames()) names.push_back("-" + s);
  for (const auto& l : opt.get_lnames()) names.push_back("--" + l);
  return names;
}

/// Text for roff: backslashes escaped, a leading control character made text, the dash of an
/// option (a '-' that begins a word, and the one after it) an ASCII minus, and a line break
/// allowed after the commas and bars of a list ("safety,deadlock,...", "sync|async").
[[nodiscard]] std::string roff(std::string_view text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    const bool begins_word = k == 0 || !std::isalnum(static_cast<unsigned char>(text[k - 1]));
    if (c == '\\')
      out += "\\e";
    else if (c == '-' && begins_word)
      out += "\\-";
    else
      out += c;
    if ((c == ',' || c == '|') && k + 1 < text.size() && text[k + 1] != ' ') out += "\\:";
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out.insert(0, "\\&");
  return out;
}

[[nodiscard]] std::string positional_name(const CLI::Option& opt) {
  return fmt::format("\\fI{}\\fR{}", roff(opt.get_name(true)),
                     opt.get_items_expected_max() > 1 ? "\\ ..." : "");
}

/// "sortcheck check [options] scenario", in roff.
[[nodiscard]] std::string synopsis(const std::string& program, const CLI::App& command) {
  std::string line = fmt::format("\\fB{} {}\\fR [\\fIoptions\\fR]", program, command.get_name());
  for (const auto* p : positionals(command)) line += " " + positional_name(*p);
  return line;
}

void write_option(const CLI::Option& opt, std::ostream& out) {
  std::vector<std::string> names;
  for (const auto& n : spellings(opt)) names.push_back(fmt::format("\\fB{}\\fR", roff(n)));
  const Takes t = takes(opt);
  std::string value;
  if (t.value)
    value = fmt::format(" \\fI{}\\fR{}", t.choices.empty() ? t.type : roff(joined(t.choices, "|")),
                        t.repeated ? "\\ ..." : "");
  out << fmt::format(".TP\n{}{}\n{}", fmt::join(names, ", "), value, roff(opt.get_description()));
  if (t.value && t.choices.empty() && !t.constraint.empty())
    out << fmt::format(" (\\fI{}\\fR)", roff(t.constraint));
  if (!opt.get_default_str().empty())
    out << fmt::format(". Default: \\fB{}\\fR", roff(opt.get_default_str()));
  out << ".\n";
}

/// A footer "Exit status: 0 ...; 1 ...; 4 ..." as a list of statuses.
void write_exit_statuses(std::string footer, std::ostream& out) {
  const std::string head = "Exit status: ";
  if (footer.starts_with(head)) footer.erase(0, head.size());
  if (!footer.empty() && footer.back() == '.') footer.pop_back();
  // Each status begins with its code: "; " before a digit and a space ends the one before.
  auto next = [&](std::size_t from) {
    for (auto k = footer.find("; ", from); k != std::string::npos; k = footer.find("; ", k + 1))
      if (k + 3 < footer.size() && std::isdigit(static_cast<unsigned char>(footer[k + 2])) &&
          footer[k + 3] == ' ')
        return k;
    return footer.size();
  };
  for (std::size_t begin = 0; begin < footer.size();) {
    const std::size_t end = next(begin);
    const std::string item = footer.substr(begin, end - begin);
    const auto space = item.find(' ');
    out << fmt::format(".TP\n.B {}\n{}.\n", item.substr(0, space), roff(item.substr(space + 1)));
    begin = end + 2;
  }
}

/// The prose of the two man pages (roff).
const ManPageProse sortcheck_prose{
    .program = "sortcheck",
    .description =
        "sortcheck explores every reachable state of a small scenario of the protocol (robots "
        "sweeping subareas, moving large objects together, possibly deadlocking) and either "
        "says the checked properties hold on the whole space, or prints the shortest "
        "counterexample as a trace to read against the paper's state diagram and to replay.\n"
        ".PP\n"
        "Each command below is also described by \\fBsortcheck\\fR \\fIcommand\\fR "
        "\\fB\\-\\-help\\fR, from the same parser as this page.\n",
    .files =
        ".TP\n.I SCENARIO.toml\n"
        "A scenario: the area, the agents, the objects, and optionally [variants] "
        "(docs/scenario-format.md in the source).\n"
        ".TP\n.I FAMILY.toml\n"
        "A family of scenarios for \\fBsweep\\fR, or a random family ([generate]) for "
        "\\fBsimulate\\fR and \\fBgenerate\\fR.\n"
        ".TP\n.I TRACE.json\n"
        "A trace written by \\fBcheck \\-\\-trace\\-json\\fR or \\fBsimulate\\fR, read by "
        "\\fBreplay\\fR and \\fBexplore\\fR; its schema is docs/\\:schemas/\\:trace.schema.json, "
        "that of the \\fB\\-\\-json\\fR summaries docs/\\:schemas/\\:*-summary.schema.json.\n"
        ".TP\n.I lib/cmake/sortcheck/\n"
        "Under the installation prefix (/usr for the package): the CMake package of the C++ "
        "API, find_package(sortcheck CONFIG) (docs/api.md).\n",
    .see_also =
        ".BR sortcheck\\-mpi (1),\n.BR dot (1).\n.PP\n"
        "The documentation in the source: README.md, docs/cli.md, docs/model.md.\n"};

const ManPageProse mpi_prose{
    .program = "sortcheck-mpi",
    .description =
        "sortcheck\\-mpi runs \\fBsortcheck check\\fR with the exact breadth-first search "
        "distributed over MPI ranks, one process each: "
        "\\fBmpirun \\-np\\fR \\fIR\\fR \\fBsortcheck\\-mpi check\\fR \\fISCENARIO\\fR "
        "[\\fIoptions\\fR]. Rank 0 alone prints and writes files; its summary, trace and exit "
        "status are those of \\fBsortcheck check\\fR. What needs the whole search in one "
        "process (\\-\\-audit, \\-\\-search dfs, \\-\\-threads, \\-\\-race, \\-\\-checkpoint, "
        "\\-\\-graph, \\-\\-store, \\-\\-swarm, \\-\\-property termination) is refused with exit "
        "status 2 (docs/distributed.md in the source).\n",
    .files = ".TP\n.I SCENARIO.toml\nA scenario, as \\fBsortcheck check\\fR reads it.\n",
    .see_also = ".BR sortcheck (1),\n.BR mpirun (1).\n"};

}  // namespace

void write_man_page(const CLI::App& app, const ManPageProse& prose, std::ostream& out) {
  std::string upper = prose.program;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string summary = app.get_description();
  if (summary.starts_with(prose.program + ": ")) summary.erase(0, prose.program.size() + 2);
  out << fmt::format(
      ".\\\" Written by `sortcheck help-export` from the command-line parsers: do not edit.\n"
      ".TH {} 1 \"\" \"{} {}\" \"User Commands\"\n.nh\n.ad l\n.SH NAME\n{} \\- {}\n.SH SYNOPSIS\n",
      roff(upper), prose.program, SORTCHECK_VERSION, roff(prose.program), roff(summary));
  for (const auto* command : commands(app))
    out << synopsis(roff(prose.program), *command) << "\n.br\n";
  out << fmt::format("\\fB{}\\fR \\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR\n",
                     roff(prose.program));
  out << ".SH DESCRIPTION\n" << prose.description << ".SH OPTIONS\n";
  for (const auto* opt : named_options(app)) write_option(*opt, out);
  out << ".SH COMMANDS\n";
  for (const auto* command : commands(app)) {
    out << fmt::format(".SS \"{}\"\n{}.\n", synopsis(roff(prose.program), *command),
                       roff(command->get_description()));
    for (const auto* p : positionals(*command))
      out << fmt::format(".TP\n{}{}\n{}.\n", positional_name(*p),
                         p->get_required() ? " (required)" : "", roff(p->get_description()));
    for (const auto* opt : named_options(*command)) write_option(*opt, out);
    if (command->get_footer() != app.get_footer()) {
      out << fmt::format(".PP\nExit status of \\fB{}\\fR:\n", command->get_name());
      write_exit_statuses(command->get_footer(), out);
    }
  }
  out << ".SH EXIT STATUS\n";
  write_exit_statuses(app.get_footer(), out);
  out << ".SH FILES\n" << prose.files << ".SH SEE ALSO\n" << prose.see_also;
}

void write_bash_completion(const CLI::App& app, const std::string& program, std::ostream& out) {
  // The arms of one `case "$command $prev"`: an option's value, by what the option takes.
  std::map<std::string, std::vector<std::string>> choices;  // words -> "command --option"
  std::vector<std::string> paths, nothing;                  // nothing: a number, a list
  std::string commands_arms;
  auto options_of = [](const CLI::App& a) {
    std::vector<std::string> words;
    for (const auto* opt : named_options(a))
      for (const auto& n : spellings(*opt)) words.push_back(n);
    return joined(words, " ");
  };
  std::vector<std::string> names;
  for (const auto* command : commands(app)) {
    names.push_back(command->get_name());
    for (const auto* opt : named_options(*command)) {
      const Takes t = takes(*opt);
      if (!t.value) continue;
      for (const auto& n : spellings(*opt)) {
        const std::string key = fmt::format("\"{} {}\"", command->get_name(), n);
        if (!t.choices.empty())
          choices[joined(t.choices, " ")].push_back(key);
        else if (t.type == "TEXT" && !t.repeated)  // A list (KEY=VALUE..., S,T) is no path.
          paths.push_back(key);
        else
          nothing.push_back(key);
      }
    }
    commands_arms +=
        fmt::format("        {}) options=\"{}\"{} ;;\n", command->get_name(), options_of(*command),
                    positionals(*command).empty() ? "" : " files=1");
  }
  auto arm = [](const std::vector<std::string>& keys, std::string_view then) {
    return fmt::format("    {}) {};;\n", joined(keys, " | \\\n    "), then);
  };
  std::string value_arms;
  for (const auto& [words, keys] : choices)
    value_arms += arm(keys, fmt::format("words=\"{}\" ", words));
  if (!paths.empty()) value_arms += arm(paths, "files=1 ");
  if (!nothing.empty()) value_arms += arm(nothing, "");
  const std::string function = "_" + program;
  out << fmt::format(
      R"(# bash completion for {program}, written by `sortcheck help-export bash-completion` from
# the command-line parsers: do not edit. Install as
# /usr/share/bash-completion/completions/{program}, or source it.
{function}() {{
  local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}} command= i
  # --option=VALUE: bash splits it at the '=' (COMP_WORDBREAKS).
  if [[ $cur == = ]]; then cur=; elif [[ $prev == = ]]; then prev=${{COMP_WORDS[COMP_CWORD-2]}}; fi
  for ((i = 1; i < COMP_CWORD; i++)); do
    if [[ ${{COMP_WORDS[i]}} != -* ]]; then command=${{COMP_WORDS[i]}}; break; fi
  done
  local words= options= files=
  case "$command $prev" in
    # An option's value: one of its choices, a path, or nothing to offer (a number, a list).
{value_arms}    *)
      case $command in
        "") options="{top}" words="{names}" ;;
{commands_arms}      esac
      if [[ $cur == -* ]]; then words=$options files=; fi ;;
  esac
  COMPREPLY=($(compgen -W "$words" -- "$cur"))
  if [[ -n $files ]]; then COMPREPLY+=($(compgen -f -- "$cur")); fi
}}
complete -o filenames -F {function} {program}
)",
      fmt::arg("program", program), fmt::arg("function", function),
      fmt::arg("value_arms", value_arms), fmt::arg("top", options_of(app)),
      fmt::arg("names", fmt::join(names, " ")), fmt::arg("commands_arms", commands_arms));
}

CLI::App* add_help_export_command(CLI::App& app, std::string& what) {
  auto* command = app.add_subcommand(
      "help-export", "write the man page or the bash completion from these parsers (the build)");
  command->group("");  // Hidden: neither `--help` nor the man page lists it.
  command->add_option("what", what, "man, mpi-man or bash-completion")
      ->check(CLI::IsMember({"man", "mpi-man", "bash-completion"}))
      ->required();
  return command;
}

int run_help_export(const CLI::App& app, const std::string& what, std::ostream& out) {
  if (what == "bash-completion") {
    write_bash_completion(app, sortcheck_prose.program, out);
  } else if (what == "mpi-man") {
    CLI::App mpi;
    CheckRequest req;
    bool quiet = false;
    describe_mpi_command_line(mpi, req, quiet);
    write_man_page(mpi, mpi_prose, out);
  } else {
    write_man_page(app, sortcheck_prose, out);
  }
  return exit_holds;
}

}  // namespace sortcheck::cli
