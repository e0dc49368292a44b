#include "cli/commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "checker/bounds.hpp"
#include "checker/checkpoint.hpp"
#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "checker/process_memory.hpp"
#include "cli/graph_file.hpp"
#include "cli/html_view.hpp"
#include "cli/msc.hpp"
#include "cli/trace.hpp"
#include "config/scenario_file.hpp"
#include "config/toml_shape.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::cli {

namespace {

using model::ObjectSortingModel;

/// Messages by kind along one run: the counterexample, else a shortest finishing run
/// (Lin & Hsu §4.2-§4.3 compare schemes by the messages they send).
struct RunMessages {
  std::string run;  ///< "counterexample", "shortest finishing run", or "" for none.
  model::MessageTally counts{};
  std::size_t steps = 0;  ///< The run's actions.
};

/// What one check found: its execution (search, audit, the reported run) and the figures
/// the summary and the comparison table of `--strategy all` read.
struct Outcome {
  Execution exec;
  RunMessages messages;
  /// Seconds and peak memory of the whole check (loading, search, outputs); the search's
  /// own are in exec.result.stats.
  double seconds = 0, peak_memory_mb = 0;
  /// Why the reported run was not built ("" if it was, or there is none): a bound passed.
  std::string run_not_built;
  [[nodiscard]] const checker::CheckResult& result() const { return exec.result; }
  [[nodiscard]] int status() const {
    if (exec.failed_inside() || exec.audit_failed) return exit_internal;
    if (exec.audit == Audit::Disagrees) return exit_violated;
    switch (exec.result.verdict) {
      case checker::Verdict::Holds: return exit_holds;
      case checker::Verdict::Violated: return exit_violated;
      case checker::Verdict::Incomplete: return exit_incomplete;
    }
    return exit_incomplete;
  }
};

/// The race's line of the summary (checker/race.hpp).
[[nodiscard]] std::string race_text(const checker::Race& race) {
  std::string text;
  if (race.found_by == checker::Finder::Dfs)
    text = fmt::format(
        "the depth-first worker found the counterexample ({} steps after {:.1f} s{}); not "
        "known to be the shortest: the breadth-first search was at depth {}",
        race.first_steps, race.first_found_seconds.value_or(0),
        race.steps == race.first_steps ? "" : fmt::format(", shortened to {}", race.steps),
        race.bfs_depth);
  else if (race.found_by == checker::Finder::Bfs)
    text = race.first_found_seconds
               ? fmt::format(
                     "the breadth-first search found the shortest counterexample; the "
                     "depth-first worker had found one of {} steps after {:.1f} s",
                     race.first_steps, *race.first_found_seconds)
               : "the breadth-first search found the counterexample first: the shortest";
  else
    text = "the depth-first worker found no counterexample";
  return fmt::format("{} ({} runs, {} states, {:.1f} s)", text, race.worker_runs,
                     race.worker_states, race.seconds);
}

/// The summary of cli.md as one JSON object.
[[nodiscard]] nlohmann::json summary_json(const Outcome& o, const config::RunConfig& c) {
  const auto& r = o.result();
  const auto& st = r.stats;
  const auto& sel = c.selection;
  nlohmann::json j = {
      {"result", checker::verdict_name(r.verdict)},
      {"property", r.property.empty()
                       ? nlohmann::json(nullptr)
                       : nlohmann::json(std::string(properties::group_of(r.property)))},
      {"strategy", c.strategy.name},
      {"semantics", config::semantics_name(c.model.semantics)},
      {"states", st.states},
      {"transitions", st.transitions},
      {"depth", st.depth},
      {"seconds", o.seconds},
      {"search_seconds", st.seconds},
      {"states_per_second", st.states_per_second()},
      {"peak_memory_mb", o.peak_memory_mb},
      {"checked", sel.groups},
      {"reduction", checker::reduction_name(o.exec.options.reduce)},
      {"threads", st.threads},
  };
  if (st.reduced) j["reduced_expansions"] = {{"reduced", st.reduced_expanded}, {"of", st.expanded}};
  if (o.exec.audit != Audit::NotRun)
    j["audit"] = {{"result", audit_name(o.exec.audit)}, {"unreduced", o.exec.audit_detail}};
  if (!r.property.empty()) j["rule"] = r.property;
  if (!r.detail.empty()) j["detail"] = r.detail;
  if (r.verdict == checker::Verdict::Incomplete) j["bound"] = checker::stop_name(r.stop);
  if (const auto& a = r.approximation) {
    j["approximate"] = true;
    j["store"] = checker::store_name(a->store);
    j["expected_omitted"] = a->expected_omitted;
    j["omission_probability"] = a->omission_probability();
    j["store_bytes"] = st.store_bytes;
    if (a->store == checker::StoreKind::Bitstate)
      j["bitstate"] = {
          {"bits", a->log2_bits}, {"hash_functions", a->hash_count}, {"fill", a->fill}};
    if (a->swarm > 0)
      j["swarm"] = {
          {"workers", a->swarm}, {"runs", a->swarm_runs}, {"covered_states", a->covered_states}};
  }
  if (!sel.not_checked.empty()) j["not_checked"] = sel.not_checked;
  if (c.strategy.declares("detection"))
    j["detection"] = model::variant_value(c.model.readings, "detection");
  j["readings"] = readings_json(c.model.readings);
  j["coarse_readings"] = model::coarse_readings(c.model.readings);
  if (!o.run_not_built.empty()) j["run_not_built"] = o.run_not_built;
  if (const auto& race = r.race) {
    j["race"] = {{"found_by", race->found_by ? nlohmann::json(checker::finder_name(*race->found_by))
                                             : nlohmann::json(nullptr)},
                 {"shortest", race->found_by == checker::Finder::Bfs},
                 {"worker_seconds", race->seconds},
                 {"worker_runs", race->worker_runs},
                 {"worker_states", race->worker_states},
                 {"bfs_depth", race->bfs_depth}};
    if (race->first_found_seconds)
      j["race"]["worker_first"] = {{"seconds", *race->first_found_seconds},
                                   {"steps", race->first_steps}};
  }
  if (const auto& m = o.messages; !m.run.empty()) {
    nlohmann::json counts = {{"run", m.run}};
    for (std::size_t k = 0; k < m.counts.size(); ++k)
      counts[std::string(model::paper_name(static_cast<model::MessageKind>(k)))] = m.counts[k];
    j["messages"] = counts;
    j["run"] = {{"kind", m.run}, {"steps", m.steps}};
  }
  return j;
}

/// Prints the summary of cli.md: as `key: value` lines, or as one JSON object.
/// What may take a search stopped by `stop` further, for the line after "bound:".
[[nodiscard]] std::string further(checker::Stop stop, const config::RunConfig& c) {
  std::vector<std::string> tries;
  switch (stop) {
    case checker::Stop::TimeLimit: tries.emplace_back("a longer --time-limit"); break;
    case checker::Stop::MaxStates: tries.emplace_back("a larger --max-states"); break;
    case checker::Stop::MemoryLimit: tries.emplace_back("a larger --memory-limit"); break;
    case checker::Stop::Interrupted:
      tries.emplace_back("--checkpoint FILE, to resume a stopped search with --resume");
      break;
    default: break;
  }
  if (c.search.threads < 2) tries.emplace_back("--threads 2");
  tries.emplace_back("--store bitstate --bits 32 for an approximate answer (never holds)");
  return fmt::format("to go further, try {}", fmt::join(tries, ", "));
}

void print_summary(std::ostream& out, const Outcome& o, const config::RunConfig& c, bool json) {
  if (json) {
    out << summary_json(o, c).dump() << "\n";
    return;
  }
  const auto& r = o.result();
  const auto& st = r.stats;
  const auto& sel = c.selection;
  out << fmt::format("result: {}\n", checker::verdict_name(r.verdict));
  out << fmt::format("property: {}\n",
                     r.property.empty() ? "-" : std::string(properties::group_of(r.property)));
  if (!r.property.empty()) out << fmt::format("rule: {}\n", r.property);
  if (!r.detail.empty()) out << fmt::format("detail: {}\n", r.detail);
  if (r.verdict == checker::Verdict::Incomplete && r.stop == checker::Stop::Approximate)
    out << "bound: approximate (the search found nothing, but its store may have missed "
           "states: no verdict)\n";
  else if (r.stop == checker::Stop::InternalError)
    out << "bound: internal-error (an exception inside the search, in `detail`: a defect of "
           "sortcheck, not of the scenario; no verdict)\n";
  else if (r.stop == checker::Stop::OutOfMemory)
    out << "bound: memory (the machine's memory ran out during the search; no verdict)\n";
  else if (r.verdict == checker::Verdict::Incomplete) {
    out << fmt::format("bound: {} (the search stopped before a verdict)\n",
                       checker::stop_name(r.stop));
    out << fmt::format("reached: {} states, depth {}; {}\n", st.states, st.depth,
                       further(r.stop, c));
  }
  if (const auto& a = r.approximation) {
    out << fmt::format("approximate: true\nstore: {}\n", checker::store_name(a->store));
    if (a->store == checker::StoreKind::Bitstate)
      out << fmt::format("bitstate: 2^{} bits, {} hash functions, {:.4f} full\n", a->log2_bits,
                         a->hash_count, a->fill);
    out << fmt::format("expected_omitted: {:.3g} states (omission probability at most {:.3g})\n",
                       a->expected_omitted, a->omission_probability());
    if (a->swarm > 0)
      out << fmt::format("swarm: {} workers, {} runs, about {:.0f} distinct states covered\n",
                         a->swarm, a->swarm_runs, a->covered_states);
    out << fmt::format("store_bytes: {}\n", st.store_bytes);
  }
  out << fmt::format("checked: {}\n", fmt::join(sel.groups, ","));
  if (!sel.not_checked.empty())
    out << fmt::format("not checked: {}\n", fmt::join(sel.not_checked, ","));
  out << fmt::format("strategy: {}\nsemantics: {}\n", c.strategy.name,
                     config::semantics_name(c.model.semantics));
  if (c.strategy.declares("detection"))
    out << fmt::format("detection: {}\n", model::variant_value(c.model.readings, "detection"));
  out << fmt::format("readings: {}\n", config::readings_text(c.model.readings));
  if (const auto coarse = model::coarse_readings(c.model.readings); !coarse.empty())
    out << fmt::format(
        "coarse: {} (a verdict about fewer interleavings than the default model's)\n",
        fmt::join(coarse, ", "));
  out << fmt::format("reduction: {}\n", checker::reduction_name(o.exec.options.reduce));
  if (st.reduced)
    out << fmt::format("reduced_expansions: {} of {}\n", st.reduced_expanded, st.expanded);
  if (o.exec.audit != Audit::NotRun)
    out << fmt::format("audit: {} (unreduced: {})\n", audit_name(o.exec.audit),
                       o.exec.audit_detail);
  out << fmt::format("threads: {}\n", st.threads);
  if (r.race) out << fmt::format("race: {}\n", race_text(*r.race));
  out << fmt::format("states: {}\ntransitions: {}\ndepth: {}\n", st.states, st.transitions,
                     st.depth);
  out << fmt::format("seconds: {:.3f}\nstates_per_second: {:.0f}\npeak_memory_mb: {:.1f}\n",
                     o.seconds, st.states_per_second(), o.peak_memory_mb);
  if (!o.run_not_built.empty())
    out << fmt::format("run: not built, {} passed after the search\n", o.run_not_built);
  if (!o.messages.run.empty())
    out << fmt::format("messages ({}): {}\n", o.messages.run, messages_text(o.messages.counts));
}

/// What an approximate search (docs/approximate.md) cannot do besides what configure()
/// refuses: the outputs and audits that need the exact store.
void refuse_with_approximate(const CheckRequest& req, const checker::CheckOptions& options) {
  if (options.store == checker::StoreKind::Exact) return;
  const std::string mode = req.run.approximate_mode();
  const auto refuse = [&](bool given, const char* option) {
    if (given) throw UsageError(fmt::format("{} does not take {}", mode, option));
  };
  refuse(!req.checkpoint_file.empty() || !req.resume_file.empty(), "--checkpoint or --resume");
  refuse(!req.graph_file.empty(), "--graph");
  refuse(req.audit, "--audit");
}

/// `o` with the whole check's seconds since `origin` and the process's peak memory.
[[nodiscard]] Outcome finished(Outcome o, checker::Clock::time_point origin) {
  o.seconds = std::chrono::duration<double>(checker::Clock::now() - origin).count();
  o.peak_memory_mb = static_cast<double>(checker::peak_rss_bytes()) / (1024.0 * 1024.0);
  return o;
}

/// Writes `text` to `file`, or to `out` when no file is named (`--trace`).
void write_text_output(const std::string& file, std::ostream& out, const std::string& text) {
  if (file.empty())
    out << text;
  else
    write_file(file, text);
}

/// The scenario file and its text, loaded once for every set a request names.
struct Loaded {
  std::string text;
  model::Scenario scenario;
};
[[nodiscard]] Loaded load(const CheckRequest& req) {
  std::string text = read_file(req.scenario);
  model::Scenario scenario = config::parse_scenario(text, req.scenario);
  return {std::move(text), std::move(scenario)};
}

/// The model `c` describes. A scenario the model refuses (model::World's checks) is the
/// user's input: exit 2, naming the file. Whatever the search throws later is not.
[[nodiscard]] ObjectSortingModel build_model(const config::RunConfig& c, const std::string& file) {
  try {
    return c.build();
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: {}", file, e.what()));
  }
}

/// Checks `c` and writes the outputs `req` asks for (trace, JSON trace, graph, chart,
/// viewer); the summary is the caller's. Its bounds count from `origin` and cover the
/// search, the termination analysis and the building of the reported run.
[[nodiscard]] Outcome check(const config::RunConfig& c, const CheckRequest& req,
                            const std::string& text, std::ostream& out, std::ostream& err,
                            checker::Clock::time_point origin) {
  const ObjectSortingModel m = build_model(c, req.scenario);
  for (const auto& note : c.notes) err << "note: " << note << "\n";
  if (!c.selection.not_checked.empty())
    err << fmt::format("note: not checked: {}\n", fmt::join(c.selection.not_checked, ", "));
  refuse_with_approximate(req, c.search);
  checker::Graph graph{.max_states = max_graph_states};
  const auto adjust = [&](checker::CheckOptions& options) {
    options.progress_label = req.progress_label;
    if (!req.checkpoint_file.empty() || !req.resume_file.empty()) {
      if (options.threads > 1)
        err << "note: --checkpoint and --resume run the search on one thread\n";
      options.threads = 1;
      options.checkpoint = req.checkpoint_file;
      options.checkpoint_seconds = req.checkpoint_seconds;
      options.resume = req.resume_file;
      // What is searched, all of it: a checkpoint of anything else is refused.
      options.fingerprint =
          nlohmann::json{
              {"sortcheck", SORTCHECK_VERSION},  // Another build may step the model otherwise.
              {"scenario", text},
              {"inbox_capacity", m.world().inbox_capacity()},
              {"strategy", c.strategy.name},
              {"semantics", config::semantics_name(c.model.semantics)},
              {"latency", c.model.latency},
              {"readings", readings_json(c.model.readings)},
              {"monitors", c.model.monitors},
              {"properties", c.selection.groups},
              {"search", req.run.search},
              {"reduce", checker::reduction_name(c.search.reduce)}}
              .dump();
    }
    // --graph explores on one thread.
    if (options.threads > 1 && !req.graph_file.empty()) {
      if (req.run.threads > 1)
        err << fmt::format("note: --graph explores on one thread; --threads {} ignored\n",
                           req.run.threads);
      options.threads = 1;
    }
  };
  Outcome o;
  o.exec = execute(m, c,
                   {.audit = req.audit,
                    .progress = req.progress ? stderr : nullptr,
                    .graph = req.graph_file.empty() ? nullptr : &graph,
                    .explorer = req.explorer,
                    .origin = origin,
                    .adjust = adjust},
                   err);
  const Execution& e = o.exec;
  const auto& result = e.result;
  const bool violated = e.violated();
  if (e.failed_inside())
    err << fmt::format("sortcheck: internal error during the search: {}\n", result.detail);
  const auto& indices = e.indices();
  const auto& run = e.run;
  if (run && e.failed_inside()) {
    // The trace to the failing state, for the report; no other output claims anything.
    write_text_output(req.trace_file, out,
                      readable_trace(m, *run,
                                     {.scenario_file = req.scenario,
                                      .scenario_text = text,
                                      .search = e.search_name(),
                                      .internal_error = result.detail}));
    return finished(std::move(o), origin);
  }
  if (run) {
    o.messages = {violated ? "counterexample" : "shortest finishing run", count_messages(*run),
                  run->path.actions.size()};
  } else if (e.run_bound != checker::Bound::None) {
    o.run_not_built = checker::bound_name(e.run_bound);
    err << fmt::format("note: {} passed after the search: the {} was not built\n", o.run_not_built,
                       violated ? "counterexample" : "shortest finishing run");
  }
  // One header for every output of the run; a finishing run (a witness) names no property.
  const auto* failed = violated ? properties::find(result.property) : nullptr;
  const TraceHeader header{.scenario_file = req.scenario,
                           .scenario_text = text,
                           .property = failed != nullptr ? result.property : std::string(),
                           .property_cite = failed != nullptr ? std::string(failed->cite) : "",
                           .search = e.search_name(),
                           .cycle_start = result.cycle_start,
                           .detail = result.detail};
  const auto write_trace = [&](const std::string& trace) {
    write_text_output(req.trace_file, out, trace);
    if (!req.trace_json_file.empty())
      write_file(req.trace_json_file, json_trace(m, *run, header, indices.front()).dump(1) + "\n");
  };
  if (violated && run)  // execute() confirmed it.
    write_trace(readable_trace(m, *run, header) +
                fmt::format("replay: ok   action path: {}\n\n", action_path_text(result.path)));
  if (!req.graph_file.empty()) {
    if (graph.total_states > max_graph_states && run) {
      err << fmt::format(
          "note: --graph: {} states, more than the {} drawn; the {} and the states one action "
          "from it are drawn instead\n",
          graph.total_states, max_graph_states,
          violated ? "counterexample" : "shortest finishing run");
      std::ostringstream dot;
      write_path_dot(m, run->path, dot);
      write_file(req.graph_file, dot.str());
    } else if (graph.total_states > max_graph_states) {
      err << fmt::format(
          "note: --graph: {} states, more than the {} drawn, and no run to draw; "
          "no graph written\n",
          graph.total_states, max_graph_states);
    } else {
      std::ostringstream dot;
      write_dot(m, graph, violated && run ? &run->path : nullptr, dot);
      write_file(req.graph_file, dot.str());
    }
  }
  // The witness replays like a counterexample: it names no property.
  if (req.witness && result.verdict == checker::Verdict::Holds && run)
    write_trace(readable_trace(m, *run, header) + "\n");
  if (!req.msc_file.empty() || !req.html_file.empty()) {
    if (!run) {
      err << "note: --msc, --html: no run to draw (no counterexample and no finishing run)\n";
    } else {
      const std::string title =
          fmt::format("{}: {} under {}, {}", m.world().scenario().name,
                      violated ? "counterexample to " + result.property
                               : std::string("a shortest finishing run"),
                      c.strategy.name, config::semantics_name(c.model.semantics));
      const std::string chart = msc_svg(m, *run, title);
      if (!req.msc_file.empty()) write_file(req.msc_file, chart);
      if (!req.html_file.empty())
        write_file(req.html_file,
                   html_view(m, json_trace(m, *run, header, indices.front()), chart, title));
    }
  }
  return finished(std::move(o), origin);
}

[[nodiscard]] int check(const CheckRequest& req, std::ostream& out, std::ostream& err) {
  check_outputs({{"--trace", req.trace_file},
                 {"--trace-json", req.trace_json_file},
                 {"--graph", req.graph_file},
                 {"--msc", req.msc_file},
                 {"--html", req.html_file},
                 {"--checkpoint", req.checkpoint_file}},
                {req.scenario});
  Loaded file = load(req);
  const config::RunConfig c = config::configure(std::move(file.scenario), req.run);
  // The bounds and the seconds reported cover the whole command, from the process's start.
  const Outcome o = check(c, req, file.text, out, err, checker::process_start());
  print_summary(out, o, c, req.json);
  return o.status();
}

/// `--strategy all`: every set on the same scenario, reading and properties, as one table
/// (Lin & Hsu §5 compare the schemes: "none of the two sets of strategies is better for
/// all cases").
[[nodiscard]] int compare(const CheckRequest& req, std::ostream& out, std::ostream& err) {
  if (!req.trace_file.empty() || !req.trace_json_file.empty() || !req.graph_file.empty() ||
      !req.msc_file.empty() || !req.html_file.empty() || req.witness)
    throw UsageError(
        "--strategy all prints one comparison table; name one set for its trace, graph, chart "
        "or witness");
  const Loaded file = load(req);
  std::vector<std::pair<config::RunConfig, Outcome>> rows;
  int status = exit_holds;
  // The time limit covers the whole command (README: bounds cover what a command does),
  // shared: each set gets an equal part of what is left, so one that ends early leaves its
  // time to the next. Each row's seconds are its own.
  const auto command_start = checker::Clock::now();
  const auto& sets = model::AllStrategySets::tables;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const auto& t = sets[k];
    config::RunSettings one = req.run;
    one.strategy = std::string(t.name);
    if (!t.declares("detection")) one.detection = "timeout";
    config::RunConfig c = config::configure(file.scenario, one);
    const auto start = checker::Clock::now();
    if (req.run.time_limit > 0) {
      const double left =
          req.run.time_limit - std::chrono::duration<double>(start - command_start).count();
      c.search.time_limit_seconds = std::max(1e-3, left / static_cast<double>(sets.size() - k));
    }
    std::ostringstream no_trace;  // A violation's trace is not part of the table.
    CheckRequest labelled = req;
    labelled.progress_label = std::string(t.name);
    Outcome o = check(c, labelled, file.text, no_trace, err, start);
    const int code = o.status();
    // An internal error outranks every verdict; a violation, an incomplete row.
    if (code == exit_internal || (status != exit_internal && code == exit_violated) ||
        (code == exit_incomplete && status == exit_holds))
      status = code;
    rows.emplace_back(c, std::move(o));
  }
  const char* verdict = status == exit_violated ? "violated"
                        : status == exit_holds  ? "holds"
                                                : "incomplete";
  // An approximate store's rows are all approximate: the table says so at its top level too.
  const bool approximate = rows.front().second.result().approximation.has_value();
  if (req.json) {
    nlohmann::json table = nlohmann::json::array();
    for (const auto& [c, o] : rows) table.push_back(summary_json(o, c));
    nlohmann::json j{{"result", verdict}, {"comparison", table}};
    if (approximate) j["approximate"] = true;
    out << j.dump() << "\n";
    return status;
  }
  std::string kinds;
  for (int k = 0; k < model::message_kind_count; ++k)
    kinds += fmt::format(" {} |", model::paper_name(static_cast<model::MessageKind>(k)));
  out << fmt::format("| strategy | result | property | states | transitions | run | steps |{}\n",
                     kinds);
  out << "|---|---|---|---|---|---|---|";
  for (int k = 0; k < model::message_kind_count; ++k) out << "---|";
  out << "\n";
  for (const auto& [c, o] : rows) {
    const auto& r = o.result();
    const bool has_run = !o.messages.run.empty();
    std::string counts;
    for (const auto n : o.messages.counts)
      counts += has_run ? fmt::format(" {} |", n) : std::string(" - |");
    out << fmt::format("| {} | {} | {} | {} | {} | {} | {} |{}\n", c.strategy.name,
                       checker::verdict_name(r.verdict),
                       r.property.empty() ? "-" : std::string(properties::group_of(r.property)),
                       r.stats.states, r.stats.transitions, has_run ? o.messages.run : "-",
                       has_run ? std::to_string(o.messages.steps) : "-", counts);
  }
  const config::RunConfig& first = rows.front().first;
  out << fmt::format("result: {}\nchecked: {}\nsemantics: {}\nreadings: {}\n", verdict,
                     fmt::join(first.selection.groups, ","), req.run.semantics,
                     config::readings_text(first.model.readings));
  if (approximate)
    out << fmt::format("approximate: true ({}: no row can hold)\n", req.run.approximate_mode());
  out << "run: the counterexample, else a shortest finishing run; steps and messages along it\n";
  return status;
}

}  // namespace

int run_variants(std::ostream& out) {
  out << "Readings of the rules Lin & Hsu leave open. Set with --variant KEY=VALUE or a\n"
         "[variants] table in a scenario or family file; the first value is the default.\n";
  for (const auto& v : model::variant_catalogue()) {
    out << fmt::format("\n{}: {}  (default {})\n", v.key, fmt::join(v.values, " | "),
                       v.values.front());
    out << fmt::format("  applies: {}\n  reads:   {}\n  values:  {}\n", v.applies, v.passage,
                       v.meaning);
  }
  return exit_holds;
}

int run_check(const CheckRequest& request, std::ostream& out, std::ostream& err) {
  return guarded_command(err, [&] {
    return request.run.strategy == "all" ? compare(request, out, err) : check(request, out, err);
  });
}

int guarded_command(std::ostream& err, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ScenarioError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const UsageError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const checker::CheckpointError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::bad_alloc&) {
    err << "sortcheck: out of memory outside the search (building its outputs)\n";
    return exit_incomplete;
  } catch (const std::exception& e) {  // Not the user's input: that is refused above.
    err << "sortcheck: internal error: " << e.what()
        << " (a defect of sortcheck, not of the input)\n";
    return exit_internal;
  }
  return exit_usage;
}

}  // namespace sortcheck::cli
