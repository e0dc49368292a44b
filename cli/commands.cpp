#include "cli/commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "checker/explorer.hpp"
#include "checker/path.hpp"
#include "cli/graph_file.hpp"
#include "cli/html_view.hpp"
#include "cli/msc.hpp"
#include "cli/scenario_file.hpp"
#include "cli/trace.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::cli {

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw UsageError(path + ": not a readable file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw UsageError(path + ": cannot write");
}

model::StrategyTable strategy_named(const std::string& name,
                                    std::span<const model::StrategyTable> extra) {
  if (const auto s = model::find_strategy(name)) return *s;
  for (const auto& t : extra)
    if (t.name == name) return t;
  throw UsageError(
      fmt::format("unknown strategy '{}' (expected {})", name, model::strategy_names()));
}

model::Semantics semantics_named(const std::string& name) {
  if (name == "sync") return model::Semantics::Sync;
  if (name == "async") return model::Semantics::Async;
  throw UsageError(fmt::format("unknown semantics '{}' (expected sync|async)", name));
}

model::Readings readings_for(const model::Readings& file, const std::string& detection,
                             const std::vector<std::string>& variants,
                             const model::StrategyTable& strategy, std::ostream& err) {
  model::Readings r = file;
  if (detection != "timeout") (void)model::set_variant(r, "detection", detection);
  for (const std::string& kv : variants) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError(
          fmt::format("--variant {}: expected KEY=VALUE (see 'sortcheck variants')", kv));
    if (const std::string error = model::set_variant(r, kv.substr(0, eq), kv.substr(eq + 1));
        !error.empty())
      throw UsageError("--variant " + kv + ": " + error);
  }
  if (r.detection != model::DetectionMode::Timeout &&
      strategy.handling != model::DeadlockHandling::Detection)
    throw UsageError(
        "--detection applies to --strategy detection only (as does variant detection)");
  // A reading of another strategy set's rule changes nothing here: say so.
  const model::Readings defaults;
  if (r.priority_leave != defaults.priority_leave && strategy.name != "priority")
    err << "note: variant priority-leave applies to --strategy priority; no effect here\n";
  if (r.feasible_l != defaults.feasible_l && strategy.name != "feasible")
    err << "note: variant feasible-l applies to --strategy feasible; no effect here\n";
  return r;
}

std::string readings_text(const model::Readings& r) {
  const auto changed = model::non_default_readings(r);
  return changed.empty() ? std::string("defaults") : fmt::format("{}", fmt::join(changed, " "));
}

namespace {

using model::ObjectSortingModel;

/// Messages by kind along one run: the counterexample, else a shortest finishing run
/// (Lin & Hsu §4.2-§4.3 compare schemes by the messages they send).
struct RunMessages {
  std::string run;  ///< "counterexample", "shortest finishing run", or "" for none.
  model::MessageTally counts{};
  std::size_t steps = 0;  ///< The run's actions.
};

/// Which reduction ran, and what the audit found.
struct ReductionReport {
  std::string name = "none";  ///< none|por
  std::string audit;          ///< "" = no audit; else agrees|disagrees|inconclusive.
  std::string audit_detail;   ///< The unreduced search's verdict and states.
};

/// Prints the summary of cli.md: as `key: value` lines, or as one JSON object.
void print_summary(std::ostream& out, const checker::CheckResult& r, const CheckRequest& req,
                   const model::Readings& readings, const properties::Selection& sel,
                   const RunMessages& messages, const ReductionReport& reduction, bool json) {
  const auto& st = r.stats;
  nlohmann::json j = {
      {"result", checker::verdict_name(r.verdict)},
      {"property", r.property.empty()
                       ? nlohmann::json(nullptr)
                       : nlohmann::json(std::string(properties::group_of(r.property)))},
      {"strategy", req.strategy},
      {"semantics", req.semantics},
      {"states", st.states},
      {"transitions", st.transitions},
      {"depth", st.depth},
      {"seconds", st.seconds},
      {"states_per_second", st.states_per_second()},
      {"peak_memory_mb", st.peak_memory_mb},
      {"checked", sel.groups},
      {"reduction", reduction.name},
      {"threads", st.threads},
  };
  if (st.reduced) j["reduced_expansions"] = {{"reduced", st.reduced_expanded}, {"of", st.expanded}};
  if (!reduction.audit.empty())
    j["audit"] = {{"result", reduction.audit}, {"unreduced", reduction.audit_detail}};
  if (!r.property.empty()) j["rule"] = r.property;
  if (!r.detail.empty()) j["detail"] = r.detail;
  if (r.verdict == checker::Verdict::Incomplete) j["bound"] = r.incomplete_reason;
  if (!sel.not_checked.empty()) j["not_checked"] = sel.not_checked;
  if (req.strategy == "detection") j["detection"] = model::variant_value(readings, "detection");
  j["readings"] = readings_json(readings);
  if (!messages.run.empty()) {
    nlohmann::json counts = {{"run", messages.run}};
    for (std::size_t k = 0; k < messages.counts.size(); ++k)
      counts[std::string(model::paper_name(static_cast<model::MessageKind>(k)))] =
          messages.counts[k];
    j["messages"] = counts;
    j["run"] = {{"kind", messages.run}, {"steps", messages.steps}};
  }
  if (json) {
    out << j.dump() << "\n";
    return;
  }
  out << fmt::format("result: {}\n", checker::verdict_name(r.verdict));
  out << fmt::format("property: {}\n",
                     r.property.empty() ? "-" : std::string(properties::group_of(r.property)));
  if (!r.property.empty()) out << fmt::format("rule: {}\n", r.property);
  if (!r.detail.empty()) out << fmt::format("detail: {}\n", r.detail);
  if (r.verdict == checker::Verdict::Incomplete)
    out << fmt::format("bound: {} (the search stopped before a verdict)\n", r.incomplete_reason);
  out << fmt::format("checked: {}\n", fmt::join(sel.groups, ","));
  if (!sel.not_checked.empty())
    out << fmt::format("not checked: {}\n", fmt::join(sel.not_checked, ","));
  out << fmt::format("strategy: {}\nsemantics: {}\n", req.strategy, req.semantics);
  if (req.strategy == "detection")
    out << fmt::format("detection: {}\n", model::variant_value(readings, "detection"));
  out << fmt::format("readings: {}\n", readings_text(readings));
  out << fmt::format("reduction: {}\n", reduction.name);
  if (st.reduced)
    out << fmt::format("reduced_expansions: {} of {}\n", st.reduced_expanded, st.expanded);
  if (!reduction.audit.empty())
    out << fmt::format("audit: {} (unreduced: {})\n", reduction.audit, reduction.audit_detail);
  out << fmt::format("threads: {}\n", st.threads);
  out << fmt::format("states: {}\ntransitions: {}\ndepth: {}\n", st.states, st.transitions,
                     st.depth);
  out << fmt::format("seconds: {:.3f}\nstates_per_second: {:.0f}\npeak_memory_mb: {:.1f}\n",
                     st.seconds, st.states_per_second(), st.peak_memory_mb);
  if (!messages.run.empty())
    out << fmt::format("messages ({}): {}\n", messages.run, messages_text(messages.counts));
}

/// --audit: the same search without reduction; their verdicts must agree wherever both
/// searches are complete (docs/reduction.md "Audit").
void audit(const ObjectSortingModel& m, const properties::Selection& selection,
           checker::CheckOptions options, const checker::CheckResult& reduced,
           ReductionReport& report, std::ostream& err) {
  if (!reduced.stats.reduced) {
    err << "note: --audit: no reduction ran, nothing to compare\n";
    return;
  }
  options.reduce = false;
  options.graph = nullptr;
  const auto full =
      checker::explore(m, std::span<const properties::Property>(selection.properties), options);
  report.audit_detail =
      fmt::format("{}{}, {} states", checker::verdict_name(full.verdict),
                  full.property.empty() ? "" : " (" + full.property + ")", full.stats.states);
  if (full.verdict == checker::Verdict::Incomplete ||
      reduced.verdict == checker::Verdict::Incomplete)
    report.audit = "inconclusive";
  else
    report.audit = full.verdict == reduced.verdict ? "agrees" : "disagrees";
  if (report.audit == "disagrees")
    err << fmt::format("sortcheck: --audit: the reduced search says {}, the unreduced {}\n",
                       checker::verdict_name(reduced.verdict), report.audit_detail);
}

[[nodiscard]] int check(const CheckRequest& req, std::ostream& out, std::ostream& err) {
  const auto semantics = semantics_named(req.semantics);
  if (req.latency < 1 || req.latency > 255) throw UsageError("--latency must be between 1 and 255");
  if (semantics == model::Semantics::Async && req.latency != 1)
    throw UsageError("--latency applies to --semantics sync only");
  if (req.search != "bfs" && req.search != "dfs")
    throw UsageError(fmt::format("unknown search '{}' (expected bfs|dfs)", req.search));
  const auto strategy = strategy_named(req.strategy);
  if (req.detection != "timeout" && req.detection != "probe")
    throw UsageError(fmt::format("unknown detection '{}' (expected timeout|probe)", req.detection));
  auto selection = properties::select(req.properties);
  std::string not_applicable;
  if (semantics == model::Semantics::Async && !selection.sync_only().empty() && selection.all) {
    // `all` under async: the clock-reading claims do not apply; say so, never claim them.
    not_applicable = fmt::format("{}", fmt::join(selection.sync_only(), ", "));
    selection.drop(selection.sync_only());
  }
  const std::string text = read_file(req.scenario);
  model::Scenario scenario = parse_scenario(text, req.scenario);
  if (req.inbox_capacity > 0) scenario.inbox_capacity = req.inbox_capacity;
  if (semantics == model::Semantics::Async && !selection.sync_only().empty())
    throw UsageError(
        fmt::format("--property {}: read off the sync clock, these claims do not apply under async "
                    "(docs/model.md \"Timed claims\"); theorem1 does, in each agent's own time",
                    fmt::join(selection.sync_only(), ", ")));
  const model::Readings readings =
      readings_for(scenario.readings, req.detection, req.variants, strategy, err);
  const ObjectSortingModel m(model::World(std::move(scenario)), strategy,
                             {.semantics = semantics,
                              .latency = req.latency,
                              .readings = readings,
                              .monitors = selection.needs_monitors()});
  if (!not_applicable.empty())
    err << fmt::format("note: {} do not apply under async, not checked\n", not_applicable);
  if (!selection.not_checked.empty())
    err << fmt::format("note: not checked: {}\n", fmt::join(selection.not_checked, ", "));
  // Worker threads: 0 = every core. DFS and --graph explore on one thread.
  unsigned threads =
      req.threads != 0 ? req.threads : std::max(1u, std::thread::hardware_concurrency());
  if (threads > 1 && (req.search == "dfs" || !req.graph_file.empty())) {
    if (req.threads > 1)
      err << fmt::format("note: {} explores on one thread; --threads {} ignored\n",
                         req.search == "dfs" ? "--search dfs" : "--graph", req.threads);
    threads = 1;
  }

  std::uint32_t reads = 0;
  for (const auto& p : selection.properties) reads |= p.reads;
  ReductionReport reduction;
  if (req.reduce == "por") {
    if (semantics != model::Semantics::Async)
      throw UsageError(
          "--reduce por applies to --semantics async only: under sync a state has one action "
          "but for ties and latency choices");
    if (!m.reduction_applies(reads))
      throw UsageError(fmt::format(
          "--reduce por does not preserve {} (timed claims read every step); use --reduce none",
          fmt::join(selection.groups, ",")));
  }
  if (req.reduce == "por" || (req.reduce.empty() && m.reduction_applies(reads)))
    reduction.name = "por";

  checker::Graph graph{.max_states = max_graph_states};
  const checker::CheckOptions options{
      .order = req.search == "dfs" ? checker::SearchOrder::Dfs : checker::SearchOrder::Bfs,
      .max_states = req.max_states,
      .time_limit_seconds = req.time_limit,
      .memory_limit_mb = req.memory_limit_mb,
      .progress = req.progress ? stderr : nullptr,
      .graph = req.graph_file.empty() ? nullptr : &graph,
      .reduce = reduction.name == "por",
      .threads = threads,
  };
  const auto result =
      checker::explore(m, std::span<const properties::Property>(selection.properties), options);
  if (req.audit) audit(m, selection, options, result, reduction, err);

  // The reported run, rebuilt once: the counterexample, else a shortest finishing run.
  const bool violated = result.verdict == checker::Verdict::Violated;
  // Executed once with logs; every output below reads it.
  std::optional<RecordedRun> run;
  if (const auto& indices = violated ? result.path : result.end_path; !indices.empty()) {
    std::string why;
    auto path = checker::replay_indices(m, indices, &why);
    if (!path) throw std::logic_error("explored run does not replay: " + why);
    run = record(m, std::move(*path));
  }
  const auto& indices = violated ? result.path : result.end_path;
  // One header for every output of the run; a finishing run (a witness) names no property.
  const auto* failed = violated ? properties::find(result.property) : nullptr;
  const TraceHeader header{.scenario_file = req.scenario,
                           .scenario_text = text,
                           .property = failed != nullptr ? result.property : std::string(),
                           .property_cite = failed != nullptr ? std::string(failed->cite) : "",
                           .search = req.search,
                           .cycle_start = result.cycle_start,
                           .detail = result.detail};
  if (violated) {
    const Path* path = &run->path;
    // Validate before printing: the final state must violate the property.
    for (const auto& p : selection.properties)
      if (p.name == result.property && p.expectation == checker::Expectation::Always &&
          p.holds(m, path->states.back()))
        throw std::logic_error("replayed counterexample does not violate " + result.property);
    const std::string trace =
        readable_trace(m, *run, header) +
        fmt::format("replay: ok   action path: {}\n\n", fmt::join(result.path, "/"));
    if (req.trace_file.empty())
      out << trace;
    else
      write_file(req.trace_file, trace);
    if (!req.trace_json_file.empty())
      write_file(req.trace_json_file, json_trace(m, *run, header, indices.front()).dump(1) + "\n");
  }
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
      write_dot(m, graph, violated ? &run->path : nullptr, dot);
      write_file(req.graph_file, dot.str());
    }
  }
  if (req.witness && result.verdict == checker::Verdict::Holds && run) {
    const std::string trace = readable_trace(m, *run, header) + "\n";
    if (req.trace_file.empty())
      out << trace;
    else
      write_file(req.trace_file, trace);
    // The witness replays like a counterexample: it names no property.
    if (!req.trace_json_file.empty())
      write_file(req.trace_json_file, json_trace(m, *run, header, indices.front()).dump(1) + "\n");
  }
  if (!req.msc_file.empty() || !req.html_file.empty()) {
    if (!run) {
      err << "note: --msc, --html: no run to draw (no counterexample and no finishing run)\n";
    } else {
      const std::string title = fmt::format("{}: {} under {}, {}", m.world().scenario().name,
                                            violated ? "counterexample to " + result.property
                                                     : std::string("a shortest finishing run"),
                                            req.strategy, req.semantics);
      const std::string chart = msc_svg(m, *run, title);
      if (!req.msc_file.empty()) write_file(req.msc_file, chart);
      if (!req.html_file.empty())
        write_file(req.html_file,
                   html_view(m, json_trace(m, *run, header, indices.front()), chart, title));
    }
  }
  RunMessages messages;
  if (run)
    messages = {violated ? "counterexample" : "shortest finishing run", count_messages(*run),
                run->path.actions.size()};
  print_summary(out, result, req, m.options().readings, selection, messages, reduction, req.json);
  if (reduction.audit == "disagrees") return exit_violated;
  switch (result.verdict) {
    case checker::Verdict::Holds: return exit_holds;
    case checker::Verdict::Violated: return exit_violated;
    case checker::Verdict::Incomplete: return exit_incomplete;
  }
  return exit_incomplete;
}

/// `--strategy all`: every set on the same scenario, reading and properties, as one table
/// (Lin & Hsu §5 compare the schemes: "none of the two sets of strategies is better for
/// all cases"). Each row is that set's own `check --json` summary.
[[nodiscard]] int compare(const CheckRequest& req, std::ostream& out, std::ostream& err) {
  if (!req.trace_file.empty() || !req.trace_json_file.empty() || !req.graph_file.empty() ||
      !req.msc_file.empty() || !req.html_file.empty() || req.witness)
    throw UsageError(
        "--strategy all prints one comparison table; name one set for its trace, graph, chart "
        "or witness");
  nlohmann::json rows = nlohmann::json::array();
  int status = exit_holds;
  for (const auto& t : model::AllStrategySets::tables) {
    CheckRequest one = req;
    one.strategy = std::string(t.name);
    one.json = true;
    if (t.handling != model::DeadlockHandling::Detection) one.detection = "timeout";
    std::ostringstream summary;
    const int code = check(one, summary, err);
    std::string text = summary.str();
    text.pop_back();  // The summary is the last line.
    rows.push_back(nlohmann::json::parse(text.substr(text.rfind('\n') + 1)));
    if (code == exit_violated || (code == exit_incomplete && status == exit_holds)) status = code;
  }
  const auto verdict = [&](int code) {
    return code == exit_violated ? "violated" : code == exit_incomplete ? "incomplete" : "holds";
  };
  if (req.json) {
    out << nlohmann::json{{"result", verdict(status)}, {"comparison", rows}}.dump() << "\n";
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
  for (const auto& r : rows) {
    const bool has_run = r.contains("run");
    std::string counts;
    for (int k = 0; k < model::message_kind_count; ++k) {
      const std::string kind(model::paper_name(static_cast<model::MessageKind>(k)));
      counts += has_run ? fmt::format(" {} |", r["messages"][kind].get<std::uint64_t>()) : " - |";
    }
    out << fmt::format("| {} | {} | {} | {} | {} | {} | {} |{}\n", r["strategy"].get<std::string>(),
                       r["result"].get<std::string>(),
                       r["property"].is_null() ? "-" : r["property"].get<std::string>(),
                       r["states"].get<std::uint64_t>(), r["transitions"].get<std::uint64_t>(),
                       has_run ? r["run"]["kind"].get<std::string>() : "-",
                       has_run ? std::to_string(r["run"]["steps"].get<std::size_t>()) : "-",
                       counts);
  }
  model::Readings readings;  // The first set's, as its summary gives it.
  for (const auto& [key, value] : rows[0]["readings"].items())
    (void)model::set_variant(readings, key, value.get<std::string>());
  out << fmt::format("result: {}\nchecked: {}\nsemantics: {}\nreadings: {}\n", verdict(status),
                     fmt::join(rows[0]["checked"].get<std::vector<std::string>>(), ","),
                     req.semantics, readings_text(readings));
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
  try {
    if (request.strategy == "all") return compare(request, out, err);
    return check(request, out, err);
  } catch (const ScenarioError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const UsageError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    err << "sortcheck: " << request.scenario << ": " << e.what() << "\n";
  }
  return exit_usage;
}

}  // namespace sortcheck::cli
