#include "cli/check_command.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include "config/family.hpp"
#include "config/run_config.hpp"
#include "model/strategies/registry.hpp"

namespace sortcheck::cli {

const std::map<std::string, checker::Reduction>& reduction_names() {
  static const std::map<std::string, checker::Reduction> names{
      {checker::reduction_name(checker::Reduction::None), checker::Reduction::None},
      {checker::reduction_name(checker::Reduction::Por), checker::Reduction::Por}};
  return names;
}

void add_model_options(CLI::App& cmd, config::RunSettings& run, bool all_sets) {
  std::vector<std::string> choices;
  if (all_sets) choices.emplace_back("all");
  for (const auto& s : model::AllStrategySets::tables) choices.emplace_back(s.name);
  cmd.add_option("--strategy", run.strategy,
                 "strategy set: " + model::strategy_names() +
                     (all_sets ? ", or all (one table comparing every set)" : ""))
      ->check(CLI::IsMember(choices))
      ->capture_default_str();
  cmd.add_option("--semantics", run.semantics, "sync|async")
      ->check(CLI::IsMember({"sync", "async"}))
      ->capture_default_str();
  cmd.add_option("--latency", run.latency,
                 "sync only: messages arrive 1..D time units after sending")
      ->check(CLI::Range(1, 255))
      ->capture_default_str();
  cmd.add_option("--variant", run.variants,
                 "KEY=VALUE, repeatable: a reading of an open rule of the paper, over the "
                 "scenario's [variants] ('sortcheck variants' lists them)")
      ->take_all()
      ->allow_extra_args(false);
}

CLI::App* add_check_command(CLI::App& app, CheckRequest& req, bool& quiet) {
  auto* check =
      app.add_subcommand("check", "explore a scenario's reachable states and check properties");
  check->add_option("scenario", req.scenario, "scenario file (TOML)")->required();
  add_model_options(*check, req.run, true);
  check
      ->add_option("--detection", req.run.detection,
                   "--strategy detection only: timeout (2(N-1)MTT), probe (is-blocked) or "
                   "ideal (an oracle, async only; 'sortcheck variants')")
      ->check(CLI::IsMember({"timeout", "probe", "ideal"}))
      ->capture_default_str();
  check
      ->add_option("--property", req.run.properties, property_help)
      ->capture_default_str();
  check->add_option("--search", req.run.search, "bfs|dfs (bfs gives shortest counterexamples)")
      ->check(CLI::IsMember({"bfs", "dfs"}))
      ->capture_default_str();
  check
      ->add_option("--threads", req.run.threads,
                   "worker threads (0 = all cores), at most " +
                       std::to_string(config::max_threads))
      ->check(CLI::Range(0u, config::max_threads))
      ->capture_default_str();
  check
      ->add_option("--race", req.run.race,
                   "with --threads 2 or more: a depth-first worker looks for a counterexample "
                   "beside the breadth-first search for the first SECONDS (0: none); one it "
                   "finds first is reported, marked as not the shortest, unless the "
                   "breadth-first search finds one soon after")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  check
      ->add_option("--reduce", req.run.reduce,
                   "async only: none, or por (partial-order reduction; the default wherever "
                   "every selected property is preserved)")
      ->transform(CLI::CheckedTransformer(reduction_names()));
  check->add_flag("--audit", req.audit,
                  "also run the unreduced search and compare verdicts (exit 1 if they differ)");
  check->add_option("--max-states", req.run.max_states, "stop after this many states: incomplete")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  check->add_option("--time-limit", req.run.time_limit, "stop after this many seconds: incomplete")
      ->check(CLI::Range(0.001, config::max_time_limit));
  check
      ->add_option("--memory-limit", req.run.memory_limit_mb,
                   "stop at this resident memory (MB): incomplete")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 30));
  check
      ->add_option("--inbox-capacity", req.run.inbox_capacity,
                   "messages in flight to one agent (default: scenario's)")
      ->check(CLI::Range(1, 1'000'000));
  check->add_option("--trace", req.trace_file,
                    "write the readable counterexample here (default stdout)");
  check->add_option("--trace-json", req.trace_json_file,
                    "write the counterexample as JSON for replay");
  check->add_option("--graph", req.graph_file,
                    "write the explored state graph as Graphviz DOT (up to 5000 states)");
  check->add_option("--msc", req.msc_file,
                    "write the counterexample (else a shortest finishing run) as a "
                    "message-sequence chart, SVG");
  check->add_option("--html", req.html_file,
                    "write the counterexample (else a shortest finishing run) as a self-contained "
                    "HTML viewer: the chart and a step slider over the area");
  check->add_option("--checkpoint", req.checkpoint_file,
                    "save the search here every --checkpoint-every seconds and when a bound or "
                    "an interrupt stops it (one thread)");
  check->add_option("--checkpoint-every", req.checkpoint_seconds, "seconds between checkpoints")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  check
      ->add_option("--resume", req.resume_file,
                   "go on from a checkpoint of the same check (same scenario, settings and "
                   "properties) to its verdict")
      ->check(CLI::ExistingFile);
  check
      ->add_option("--store", req.run.store,
                   "exact, or an approximate visited set that may miss states and so never "
                   "reports holds: hash-compaction (64-bit hashes) or bitstate (--bits); both "
                   "search depth first")
      ->check(CLI::IsMember({"exact", "hash-compaction", "bitstate"}))
      ->each([&req](const std::string&) { req.run.store_named = true; })
      ->capture_default_str();
  check
      ->add_option("--bits", req.run.bits,
                   "bitstate and swarm: the bit array holds 2^K bits (default 30: 128 MiB)")
      ->check(CLI::Range(10u, 36u));
  check
      ->add_option("--swarm", req.run.swarm,
                   "W bitstate workers, each with its own seed and successor order, until one "
                   "finds a violation or --time-limit passes (needs --time-limit)")
      ->check(CLI::Range(1u, 256u));
  check->add_option("--seed", req.run.seed, "the approximate searches' seed (hashes, orders)")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1} << 62))
      ->capture_default_str();
  check->add_flag("--witness", req.witness,
                  "when the result holds, print a shortest run that finishes the task");
  check->add_flag("--json", req.json, "print the summary as one JSON object on the last line");
  check->add_flag("--quiet", quiet, "no progress line on stderr");
  return check;
}

void describe_mpi_command_line(CLI::App& app, CheckRequest& req, bool& quiet) {
  app.description("sortcheck-mpi: sortcheck check's exact search, distributed over MPI ranks");
  app.require_subcommand(1);
  app.set_version_flag("--version", "sortcheck-mpi " SORTCHECK_VERSION);
  app.footer(exit_status_text);
  add_check_command(app, req, quiet)->footer(exit_status_text);
}

}  // namespace sortcheck::cli
