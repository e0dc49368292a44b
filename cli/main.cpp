/// sortcheck: the composition root. Parses the command line (cli.md) and dispatches.

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "checker/bounds.hpp"
#include "cli/check_command.hpp"
#include "cli/commands.hpp"
#include "cli/diagram.hpp"
#include "cli/explore.hpp"
#include "cli/manual.hpp"
#include "cli/simulate.hpp"
#include "cli/suggest.hpp"
#include "cli/sweep.hpp"
#include "config/family.hpp"
#include "model/strategies/registry.hpp"

int main(int argc, char** argv) {
  using namespace sortcheck;
  checker::catch_interrupts();    // SIGINT, SIGTERM: the run ends incomplete, its summary printed.
  std::signal(SIGXFSZ, SIG_IGN);  // A file-size limit: the write fails, and is reported.
  CLI::App app{
      "sortcheck: an explicit-state model checker for Lin & Hsu's object-sorting protocol"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "sortcheck " SORTCHECK_VERSION);
  const std::string exit_status = cli::exit_status_text;
  app.footer(exit_status);

  cli::CheckRequest req;
  bool quiet = false;
  auto* check = cli::add_check_command(app, req, quiet);

  std::string trace_json;
  auto* replay = app.add_subcommand("replay", "re-execute a JSON trace, checking every step");
  replay->add_option("trace", trace_json, "trace written by check --trace-json")->required();
  std::string replay_under;
  replay->add_option("--strategy", replay_under,
                     "replay the schedule under this strategy set instead: where it diverges, "
                     "and whether the violation survives");
  cli::ReplayDrawings replay_draw;
  replay->add_option("--msc", replay_draw.msc_file,
                     "draw the replayed run as a message-sequence chart (SVG)");
  replay->add_option("--html", replay_draw.html_file,
                     "draw the replayed run in a self-contained viewer (HTML)");

  cli::SweepRequest sweep_req;
  auto* sweep = app.add_subcommand(
      "sweep",
      "check every scenario of a family, or a sample, under every strategy set and property");
  sweep->add_option("family", sweep_req.family, "family file (TOML)")->required();
  sweep->add_option("--out", sweep_req.out_dir, "where the smallest failing scenarios go")
      ->capture_default_str();
  sweep->add_flag("--json", sweep_req.json, "print the matrix as one JSON object");
  sweep
      ->add_option("--threads", sweep_req.threads,
                   "checks run at once, each on one thread (0 = all cores)")
      ->capture_default_str();
  sweep
      ->add_option("--sample", sweep_req.sample,
                   "check this many scenarios drawn at random, not all (family sample)")
      ->check(CLI::Range(std::uint64_t{1}, config::max_sample));
  sweep->add_option("--seed", sweep_req.seed, "the sample's seed (family seed, default 1)")
      ->check(CLI::Range(std::uint64_t{0}, config::max_seed));
  // The family file's values, overridden.
  sweep
      ->add_option(
          "--strategy", sweep_req.strategies,
          "comma list of strategy sets, or repeat (family strategies): " + model::strategy_names())
      ->delimiter(',')
      ->allow_extra_args(false);
  sweep
      ->add_option("--property", sweep_req.properties,
                   "comma list of property groups, each checked on its own, or repeat "
                   "(family properties)")
      ->delimiter(',')
      ->allow_extra_args(false);
  sweep->add_option("--semantics", sweep_req.semantics, "sync|async (family semantics)")
      ->check(CLI::IsMember({"sync", "async"}));
  sweep->add_option("--latency", sweep_req.latency, "sync only (family latency)")
      ->check(CLI::Range(1, 255));
  sweep
      ->add_option("--reduce", sweep_req.reduce,
                   "as check's: none, or por (the default wherever every property is preserved)")
      ->transform(CLI::CheckedTransformer(cli::reduction_names()));
  sweep
      ->add_option("--time-limit", sweep_req.time_limit,
                   "seconds per check, 0 = none: a check stopped is incomplete (family time_limit)")
      ->check(CLI::Range(0.0, config::max_time_limit));
  sweep
      ->add_option("--max-states", sweep_req.max_states,
                   "states per check: a check stopped is incomplete (family max_states)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  bool sweep_quiet = false;
  sweep->add_flag("--quiet", sweep_quiet, "no progress line on stderr");

  cli::SimulateRequest sim;
  auto* simulate = app.add_subcommand(
      "simulate",
      "seeded random runs of a scenario or a random family ([generate]), checking properties "
      "along each run");
  simulate->add_option("input", sim.input, "scenario or random family file (TOML)")->required();
  simulate
      ->add_option("--strategy", sim.strategies,
                   "strategy sets, comma list or repeated: " + model::strategy_names() + ", or all")
      ->delimiter(',')
      ->capture_default_str();
  simulate->add_option("--semantics", sim.semantics, "sync|async")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  simulate
      ->add_option("--latency", sim.latency, "sync only: messages arrive 1..D units after sending")
      ->check(CLI::Range(1, 255))
      ->capture_default_str();
  simulate
      ->add_option("--variant", sim.variants, "KEY=VALUE, repeatable: a reading (see 'variants')")
      ->take_all()
      ->allow_extra_args(false);
  simulate->add_option("--property", sim.properties, cli::property_help)
      ->capture_default_str();
  simulate->add_option("--runs", sim.runs, "runs per scenario (per point of a random family)")
      ->capture_default_str();
  simulate->add_option("--seed", sim.seed, "the seed every draw derives from")
      ->capture_default_str();
  simulate
      ->add_option("--draws", sim.draws,
                   "common: the strategy sets share each case's random draws (paired "
                   "comparisons); independent: each set its own")
      ->check(CLI::IsMember({"common", "independent"}))
      ->capture_default_str();
  simulate
      ->add_option("--threads", sim.threads,
                   "worker threads (0 = all cores); output does not depend on it")
      ->capture_default_str();
  simulate->add_option("--max-steps", sim.max_steps, "steps per run before it is cut (no verdict)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40))
      ->capture_default_str();
  simulate->add_option("--csv", sim.csv_file, "write one row per run here");
  simulate->add_option("--out", sim.out_dir, "where traces of violating runs go")
      ->capture_default_str();
  simulate
      ->add_option("--max-traces", sim.max_traces,
                   "traces written: those of the first violating runs in (point, run, set) order")
      ->capture_default_str();
  simulate
      ->add_option("--max-trace-bytes", sim.max_trace_bytes,
                   "bytes the traces may take in --out, all together (e.g. 200MB, 1GB): the first "
                   "that would pass it is not written, nor any later one, and the summary says so")
      ->transform(CLI::AsSizeValue(true))
      ->default_str("64MB");
  simulate
      ->add_option("--time-limit", sim.time_limit,
                   "seconds for the whole command, 0 = none: runs not begun by then are not run "
                   "(incomplete)")
      ->capture_default_str();
  simulate->add_flag("--json", sim.json, "print the summary as one JSON object");
  bool sim_quiet = false;
  simulate->add_flag("--quiet", sim_quiet, "no progress bar on stderr");

  cli::GenerateRequest gen;
  auto* generate = app.add_subcommand(
      "generate", "draw scenarios from a random family ([generate]) as scenario files");
  generate->add_option("input", gen.input, "random family file (TOML)")->required();
  generate->add_option("--count", gen.count, "scenarios per point")->capture_default_str();
  generate->add_option("--seed", gen.seed, "the seed (as simulate's: run r is simulate's run r)")
      ->capture_default_str();
  generate->add_option("--out", gen.out_dir, "where the scenario files go")->capture_default_str();

  cli::Figure1Request fig;
  auto* figure1 = app.add_subcommand(
      "figure1",
      "draw the agent state diagram (Lin & Hsu Fig. 1) as the model implements it, "
      "as Graphviz DOT: every change of state in the scenarios' explored spaces");
  figure1->add_option("scenarios", fig.scenarios, "scenario files (TOML), explored whole")
      ->required();
  figure1->add_option("--strategy", fig.strategy, "a strategy set, or all")->capture_default_str();
  figure1->add_option("--semantics", fig.semantics, "sync, async, or both")
      ->check(CLI::IsMember({"sync", "async", "both"}))
      ->capture_default_str();
  figure1->add_option("--max-states", fig.max_states, "refuse a space larger than this")
      ->capture_default_str();

  cli::ExploreRequest ex;
  auto* explore = app.add_subcommand(
      "explore",
      "a local web explorer of a scenario's states on http://127.0.0.1:PORT/ (Ctrl-C stops it)");
  explore->add_option("scenario", ex.scenario, "scenario file (TOML)")->required();
  cli::add_model_options(*explore, ex.run, false);
  explore
      ->add_option("--property", ex.run.properties,
                   "the properties judged at each state and by 'check from here', as check's")
      ->capture_default_str();
  explore->add_option("--trace", ex.trace_file,
                      "a JSON trace (check --trace-json) to open: its steps as an action path");
  explore->add_option("--path", ex.path, "an action path to open, e.g. 0/0/1 (as traces print it)");
  explore->add_option("--port", ex.port, "the port on 127.0.0.1; 0 picks a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  explore
      ->add_option("--check-time-limit", ex.check_seconds,
                   "seconds a 'check from here' may run before it ends incomplete")
      ->check(CLI::Range(0.001, config::max_time_limit))
      ->capture_default_str();

  auto* variants = app.add_subcommand(
      "variants", "list the readings of the paper's open rules: keys, values, defaults, passages");

  std::string export_what;
  auto* help_export = cli::add_help_export_command(app, export_what);

  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    sub->footer(exit_status);
  replay->footer(cli::replay_exit_status_text);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return cli::report_parse_error(app, e, "sortcheck",
                                   std::vector<std::string>(argv + 1, argv + argc), std::cerr);
  }
  req.progress = !quiet;
  sim.progress = !sim_quiet;
  sweep_req.progress = !sweep_quiet;
  const int status = [&] {
    if (check->parsed()) return cli::run_check(req, std::cout, std::cerr);
    if (help_export->parsed()) return cli::run_help_export(app, export_what, std::cout);
    if (variants->parsed()) return cli::run_variants(std::cout);
    if (figure1->parsed()) return cli::run_figure1(fig, std::cout, std::cerr);
    if (simulate->parsed()) return cli::run_simulate(sim, std::cout, std::cerr);
    if (generate->parsed()) return cli::run_generate(gen, std::cout, std::cerr);
    if (sweep->parsed()) return cli::run_sweep(sweep_req, std::cout, std::cerr);
    if (explore->parsed()) return cli::run_explore(ex, std::cout, std::cerr);
    return cli::run_replay(trace_json, std::cout, std::cerr, {}, replay_under, replay_draw);
  }();
  // A result that did not reach its reader is no result (docs/cli.md "Exit status").
  if (!cli::flush_stdout()) {
    std::cerr << "sortcheck: cannot write standard output\n";
    return cli::exit_usage;
  }
  return status;
}
