#include "cli/simulate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "checker/bounds.hpp"
#include "checker/output_file.hpp"
#include "checker/simulator.hpp"
#include "cli/commands.hpp"
#include "cli/paired_stats.hpp"
#include "cli/parallel.hpp"
#include "cli/trace.hpp"
#include "config/family.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "model/generator.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"
#include "properties/deadlock.hpp"

namespace sortcheck::cli {

namespace {

using model::ObjectSortingModel;
using RunResult = checker::RunResult<ObjectSortingModel>;

/// The random streams of a simulation, so that any run is drawn the same way whatever the
/// thread count, the other strategy sets or the number of runs: point p, run r owns
/// Random(seed, p << 40 | r << 4 | k), k = 0 for its scenario, and for the run of a set
/// 1 under `--draws common` (every set the same draws: common random numbers), 1 + the
/// set's index under `--draws independent`.
[[nodiscard]] std::uint64_t stream(std::uint64_t point, std::uint64_t run, std::uint64_t k) {
  return point << 40 | run << 4 | k;
}
constexpr std::uint64_t max_runs = std::uint64_t{1} << 36;
/// A trace whose steps would list more agents and objects than this is written compact
/// (each step's state only as its encoding): some 30 MB of JSON in full.
constexpr std::size_t full_trace_entries = 250'000;

/// A seed as `sweep` takes it, 0 to 2^63 - 1. The command line saturates a negative or too
/// large one to 2^64 - 1, which this refuses, rather than run under another seed.
void check_seed(std::uint64_t seed) {
  if (seed > config::max_seed)
    throw UsageError(fmt::format("--seed must be between 0 and {}", config::max_seed));
}

/// The set's place in the registry, then in `extra`: its independent stream is 1 + that.
[[nodiscard]] std::uint64_t set_index(std::string_view name,
                                      std::span<const model::StrategyTable> extra) {
  std::uint64_t i = 0;
  for (const auto& t : model::AllStrategySets::tables) {
    if (t.name == name) return i;
    ++i;
  }
  for (const auto& t : extra) {
    if (t.name == name) return i;
    ++i;
  }
  return i;
}

/// A strategy set and its stream number.
struct Strategy {
  model::StrategyTable table;
  std::uint64_t stream = 1;
  /// Validated once, on the first scenario; every run's model is built from it.
  std::optional<config::RunConfig> config;
};

/// What one run found: a row of the CSV.
struct RunRecord {
  std::uint64_t point = 0, run = 0;
  std::size_t strategy = 0;
  std::size_t agents = 0, objects = 0;  ///< The scenario's N and M,
  int width = 0, height = 0;            ///< and its area.
  checker::RunEnd end = checker::RunEnd::Cut;
  std::string property;
  std::uint64_t steps = 0;
  std::optional<std::uint64_t> first_deadlock;  ///< Step of the paper's configuration.
  model::MessageTally messages{};
  std::string trace;  ///< The JSON trace written for a violation ("" if none was).
};

/// The scenarios a simulation draws from: one scenario, or a random family's points.
struct Source {
  std::string text;  ///< The scenario's TOML (a fixed scenario only).
  std::optional<model::Scenario> scenario;
  config::RandomFamily family;
  [[nodiscard]] std::size_t points() const { return scenario ? 1 : family.points.size(); }
};

[[nodiscard]] Source load_source(const std::string& path) {
  Source src;
  const std::string text = read_file(path);
  const config::FileKind kind = config::file_kind(text);
  if (kind == config::FileKind::RandomFamily) {
    src.family = config::parse_random_family(text, path);
    return src;
  }
  if (kind == config::FileKind::Family)
    throw UsageError(path +
                     ": a [family] file is enumerated by 'sortcheck sweep'; simulate reads a "
                     "scenario or a random family ([generate])");
  src.scenario = config::parse_scenario(text, path);
  src.text = text;
  return src;
}

/// Everything a worker needs, fixed before the runs start.
struct Plan {
  const SimulateRequest& req;
  Source source;
  std::vector<Strategy> strategies;
  // The first set's configuration's, the same for every set: the summary's.
  model::Semantics semantics = model::Semantics::Sync;
  properties::Selection selection;
  model::Readings readings;
  /// A scenario file's models, one per set, built once for all its runs (random families
  /// draw a scenario, so a model, per run).
  std::vector<ObjectSortingModel> fixed;
};

[[nodiscard]] std::string csv_header() {
  std::string h =
      "point,run,strategy,semantics,agents,objects,width,height,outcome,property,steps,"
      "time_units,deadlock_seen,first_deadlock,draws";
  for (int k = 0; k < model::message_kind_count; ++k)
    h += fmt::format(",{}", model::paper_name(static_cast<model::MessageKind>(k)));
  return h + ",trace\n";
}

/// The scenario a random family draws for point p, run r: `simulate`'s and `generate`'s.
[[nodiscard]] model::Scenario drawn(const config::RandomFamily& family, std::uint64_t seed,
                                    std::uint64_t p, std::uint64_t r) {
  checker::Random rng(seed, stream(p, r, 0));
  model::Scenario s = model::generate_scenario(family.points[p], rng);
  s.name = fmt::format("{}-r{}", s.name, r);
  return s;
}

/// The scenario of point p, run r.
[[nodiscard]] model::Scenario scenario_of(const Plan& plan, std::uint64_t p, std::uint64_t r) {
  if (plan.source.scenario) return *plan.source.scenario;
  return drawn(plan.source.family, plan.req.seed, p, r);
}

/// A trace left unwritten: the first that would pass --max-trace-bytes (none is tried after
/// it, so what is written does not depend on how large the later ones would have been).
struct Unwritten {
  std::uint64_t point = 0, run = 0;
  std::size_t strategy = 0;
  std::uint64_t steps = 0;
  std::string property;
};

/// Writes the violating run's trace (and, for a drawn scenario, the scenario) into --out if
/// both fit in `left` bytes, streamed as the run is executed again (one step in memory, not
/// the run: a trace of 9,000 time units of 110 agents and objects is 120 MB of JSON). Adds
/// the bytes to `written` as they go, for the progress line; returns the trace's file, or
/// nothing (and no file) if it would pass `left`.
[[nodiscard]] std::optional<std::string> write_trace(const Plan& plan, const ObjectSortingModel& m,
                                                     const model::Scenario& scenario,
                                                     const RunResult& run, const RunRecord& rec,
                                                     std::uint64_t left,
                                                     std::atomic<std::uint64_t>& written) {
  std::filesystem::create_directories(plan.req.out_dir);
  std::string name =
      plan.source.scenario ? fmt::format("{}.r{}", scenario.name, rec.run) : scenario.name;
  for (char& c : name)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-' && c != '.' && c != '_')
      c = '_';
  const std::string stem =
      fmt::format("{}/{}.{}", plan.req.out_dir, name, plan.strategies[rec.strategy].table.name);
  std::string scenario_file = plan.req.input;
  std::string text = plan.source.text;
  if (!plan.source.scenario) {
    text = config::scenario_toml(scenario,
                                 fmt::format("drawn by sortcheck simulate {} --seed {}, point {} "
                                             "run {}",
                                             plan.req.input, plan.req.seed, rec.point, rec.run));
    scenario_file = fmt::format("{}/{}.toml", plan.req.out_dir, name);
    if (text.size() > left) return std::nullopt;
    left -= text.size();
  }
  std::vector<model::WorldState> initial;
  m.init_states(initial);
  const auto* p = properties::find(rec.property);
  const TraceHeader header{.scenario_file = scenario_file,
                           .scenario_text = text,
                           .property = rec.property,
                           .property_cite = p != nullptr ? std::string(p->cite) : std::string(),
                           .search = "simulate"};
  const std::string file = stem + ".trace.json";
  // Every agent and object at every step, unless that would pass some 30 MB of them.
  const bool full = (scenario.subareas.size() + scenario.objects.size()) * run.actions.size() <=
                    full_trace_entries;
  try {
    checker::OutputFile out(file);  // Removed unless committed: no partial trace is left.
    std::uint64_t bytes = 0;
    const bool whole = stream_json_trace(m, std::move(initial[run.initial]), run.actions, header,
                                         run.initial, full, [&](std::string_view piece) {
                                           if (bytes + piece.size() > left) return false;
                                           out.write(piece);
                                           bytes += piece.size();
                                           written += piece.size();
                                           return true;
                                         });
    if (!whole) {
      written -= bytes;
      return std::nullopt;
    }
    out.commit();
  } catch (const checker::OutputError& e) {
    throw UsageError(e.what());
  }
  if (!plan.source.scenario) {
    write_file(scenario_file, text);
    written += text.size();
  }
  return file;
}

/// The model of set k on one scenario.
[[nodiscard]] ObjectSortingModel model_of(const Plan& plan, const model::Scenario& scenario,
                                          std::size_t k) {
  return plan.strategies[k].config->build(scenario);
}

/// Run r of point p under set k, on `m`, recorded into `rec`. Drawn from its own stream,
/// so running it again gives the same run (traces are written that way).
[[nodiscard]] RunResult run_of(const Plan& plan, const ObjectSortingModel& m, RunRecord& rec) {
  rec.messages.fill(0);
  rec.first_deadlock.reset();
  checker::Random rng(plan.req.seed,
                      stream(rec.point, rec.run, plan.strategies[rec.strategy].stream));
  std::uint64_t seen = 0;
  auto run = checker::random_run(
      m, std::span<const properties::Property>(plan.selection.properties),
      {.max_steps = plan.req.max_steps}, rng,
      [&](model::WorldState& s, checker::Random& g, model::Action& a) {
        return m.random_step(s, g, a, &rec.messages);
      },
      [&](const model::WorldState& s) {
        if (!rec.first_deadlock && properties::is_paper_deadlock(s)) rec.first_deadlock = seen;
        ++seen;
      });
  rec.end = run.end;
  rec.property = run.property;
  rec.steps = run.actions.size();
  return run;
}

/// One run of one strategy set on one scenario.
[[nodiscard]] RunRecord simulate_one(const Plan& plan, const model::Scenario& scenario,
                                     std::uint64_t p, std::uint64_t r, std::size_t k) {
  RunRecord rec{.point = p,
                .run = r,
                .strategy = k,
                .agents = scenario.subareas.size(),
                .objects = scenario.objects.size(),
                .width = scenario.width,
                .height = scenario.height};
  if (!plan.fixed.empty())
    (void)run_of(plan, plan.fixed[k], rec);
  else
    (void)run_of(plan, model_of(plan, scenario, k), rec);
  return rec;
}

[[nodiscard]] std::string csv_row(const Plan& plan, const RunRecord& rec) {
  std::string row = fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", rec.point, rec.run,
      plan.strategies[rec.strategy].table.name, model::semantics_name(plan.semantics), rec.agents,
      rec.objects, rec.width, rec.height, checker::run_end_name(rec.end), rec.property, rec.steps,
      plan.semantics == model::Semantics::Sync ? std::to_string(rec.steps) : std::string(),
      rec.first_deadlock ? 1 : 0,
      rec.first_deadlock ? std::to_string(*rec.first_deadlock) : std::string(), plan.req.draws);
  for (const auto n : rec.messages) row += fmt::format(",{}", n);
  return row + "," + rec.trace + "\n";
}

/// One strategy set's runs, summed as they end: what the summary prints, in memory that
/// does not grow with the runs. The finish times are kept as a count per distinct value (at
/// most --max-steps + 1 of them), so that the median stays exact.
struct Tally {
  std::uint64_t runs = 0, finished = 0, stuck = 0, violated = 0, cut = 0, deadlocks = 0;
  model::MessageTally messages{};
  std::map<std::uint64_t, std::uint64_t> finish_steps;  ///< Steps -> runs finished in as many.
  std::map<std::string, std::uint64_t> violated_by;     ///< Property -> runs violating it.
  void add(const RunRecord& r) {
    ++runs;
    switch (r.end) {
      case checker::RunEnd::Finished:
        ++finished;
        ++finish_steps[r.steps];
        break;
      case checker::RunEnd::Stuck: ++stuck; break;
      case checker::RunEnd::Violated:
        ++violated;
        ++violated_by[r.property];
        break;
      case checker::RunEnd::Cut: ++cut; break;
    }
    if (r.first_deadlock) ++deadlocks;
    for (std::size_t m = 0; m < messages.size(); ++m) messages[m] += r.messages[m];
  }
};

/// The cases, each a drawn scenario run under every selected set: in how many some set's
/// run met the paper's deadlock configuration, and every later set's finish time paired
/// with the first set's on the cases both finished, apart for cases with and without a
/// deadlock (Lin & Hsu §5 compares the sets on each kind).
struct Pairing {
  explicit Pairing(std::size_t sets) : by_set(sets) {}

  std::uint64_t cases = 0, deadlock_cases = 0;
  /// By set (the first's is unused), then [0] cases without a deadlock, [1] with one.
  std::vector<std::array<PairedDifferences, 2>> by_set;

  /// One case: a record per set, in the plan's order.
  void add(std::span<const RunRecord> records) {
    assert(records.size() == by_set.size());
    ++cases;
    const bool deadlock = std::any_of(records.begin(), records.end(), [](const RunRecord& r) {
      return r.first_deadlock.has_value();
    });
    if (deadlock) ++deadlock_cases;
    const RunRecord& first = records[0];
    for (std::size_t k = 1; k < records.size(); ++k)
      if (first.end == checker::RunEnd::Finished && records[k].end == checker::RunEnd::Finished)
        by_set[k][deadlock ? 1 : 0].add(static_cast<double>(first.steps),
                                        static_cast<double>(records[k].steps));
  }
};

/// Mean, standard deviation and median of the values counted in `counts` (not empty).
struct Spread {
  double mean = 0, sd = 0, median = 0;
};
[[nodiscard]] Spread spread(const std::map<std::uint64_t, std::uint64_t>& counts) {
  Spread s;
  std::uint64_t n = 0;
  for (const auto& [x, c] : counts) {
    s.mean += static_cast<double>(x) * static_cast<double>(c);
    n += c;
  }
  s.mean /= static_cast<double>(n);
  for (const auto& [x, c] : counts)
    s.sd += static_cast<double>(c) * (static_cast<double>(x) - s.mean) *
            (static_cast<double>(x) - s.mean);
  s.sd = n > 1 ? std::sqrt(s.sd / static_cast<double>(n - 1)) : 0;
  // The i-th value in increasing order (from 0).
  const auto at = [&](std::uint64_t i) {
    for (const auto& [x, c] : counts) {
      if (i < c) return static_cast<double>(x);
      i -= c;
    }
    return 0.0;  // Not reached: i < n.
  };
  s.median = n % 2 == 1 ? at(n / 2) : (at(n / 2 - 1) + at(n / 2)) / 2;
  return s;
}

/// A progress bar with ETA on a terminal; nothing elsewhere.
class ProgressBar {
 public:
  ProgressBar(bool on, std::uint64_t total)
      : on_(on && isatty(STDERR_FILENO) != 0),
        total_(total),
        start_(std::chrono::steady_clock::now()) {}
  /// `also`: what else is going on ("writing trace 2/10, 35.1 MB"), "" if nothing.
  void show(std::uint64_t done, const std::string& also = {}) const {
    if (!on_) return;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta =
        done == 0 ? 0 : seconds * static_cast<double>(total_ - done) / static_cast<double>(done);
    const auto filled = static_cast<std::size_t>(30 * done / std::max<std::uint64_t>(total_, 1));
    std::fprintf(stderr, "\r\033[Ksimulate: [%-30s] %llu/%llu runs, %.0fs, ETA %.0fs%s%s",
                 std::string(filled, '=').c_str(), static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), seconds, eta, also.empty() ? "" : "; ",
                 also.c_str());
  }
  void finish() const {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_;
  std::uint64_t total_;
  std::chrono::steady_clock::time_point start_;
};

/// "35.1 MB" (10^6 bytes, as --max-trace-bytes's MB).
[[nodiscard]] std::string megabytes(std::uint64_t bytes) {
  return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
}

/// The traces a simulation wrote into --out.
struct Traces {
  std::uint64_t written = 0, bytes = 0;
  std::optional<Unwritten> unwritten;  ///< The first that would have passed the cap.
};

/// `bound`: "interrupted" (SIGINT or SIGTERM) or "memory" (std::bad_alloc in a run) stopped
/// the runs, "" if none did; `tallies` (one per set) count those that ran.
void print_summary(std::ostream& out, const Plan& plan, const std::vector<Tally>& tallies,
                   const Pairing& pairing, const Traces& traces,
                   const std::vector<std::pair<int, int>>& sizes, double seconds, unsigned threads,
                   const std::string& bound) {
  std::uint64_t runs = 0, violated = 0, cut = 0;
  for (const Tally& t : tallies) {
    runs += t.runs;
    violated += t.violated;
    cut += t.cut;
  }
  const std::string result = violated > 0                ? "violated"
                             : cut > 0 || !bound.empty() ? "incomplete"
                                                         : "no violation found";
  nlohmann::json j = {{"result", result},
                      {"runs", runs},
                      {"points", plan.source.points()},
                      {"seed", plan.req.seed},
                      {"semantics", plan.req.semantics},
                      {"readings", readings_json(plan.readings)},
                      {"checked", plan.selection.groups},
                      {"threads", threads},
                      {"seconds", seconds}};
  if (!plan.selection.not_checked.empty()) j["not_checked"] = plan.selection.not_checked;
  if (!bound.empty()) j["bound"] = bound;
  std::vector<std::string> lines;
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t k = 0; k < plan.strategies.size(); ++k) {
    const auto name = std::string(plan.strategies[k].table.name);
    const Tally& t = tallies[k];
    nlohmann::json s = {{"runs", t.runs},   {"finished", t.finished},
                        {"stuck", t.stuck}, {"violated", t.violated},
                        {"cut", t.cut},     {"deadlock_seen", t.deadlocks}};
    const Interval dl = wilson_interval(t.deadlocks, t.runs);
    s["deadlock_seen_ci95"] = {dl.low, dl.high};
    // Which property each violation broke: "109 violated (stuck 100, deadlock 9)".
    std::string by;
    for (const auto& [property, count] : t.violated_by)
      by += fmt::format("{}{} {}", by.empty() ? " (" : ", ", property, count);
    if (!by.empty()) by += ")";
    s["violated_by"] = t.violated_by;
    std::string line = fmt::format(
        "strategy {}: {} runs, {} finished, {} stuck, {} violated{}, {} cut; paper's deadlock in "
        "{} ({:.1f}%, 95% CI {:.1f}-{:.1f}%)",
        name, t.runs, t.finished, t.stuck, t.violated, by, t.cut, t.deadlocks,
        percent(t.deadlocks, t.runs), 100 * dl.low, 100 * dl.high);
    const std::string unit = plan.semantics == model::Semantics::Sync ? "time units" : "steps";
    if (!t.finish_steps.empty()) {
      const Spread f = spread(t.finish_steps);
      s["finish"] = {{"unit", unit}, {"mean", f.mean}, {"sd", f.sd}, {"median", f.median}};
      line += fmt::format("; {} to finish: mean {:.1f}, sd {:.1f}, median {:.1f}", unit, f.mean,
                          f.sd, f.median);
    }
    nlohmann::json msg = nlohmann::json::object();
    for (std::size_t m = 0; m < t.messages.size(); ++m)
      msg[std::string(model::paper_name(static_cast<model::MessageKind>(m)))] =
          t.runs == 0 ? 0.0 : static_cast<double>(t.messages[m]) / static_cast<double>(t.runs);
    s["messages_per_run"] = msg;
    per[name] = s;
    lines.push_back(line);
  }
  j["strategies"] = per;
  j["draws"] = plan.req.draws;
  // Each later set against the first, case by case (docs/simulation.md "Comparing
  // strategy sets"): meaningful as a paired comparison under common draws.
  const std::string unit = plan.semantics == model::Semantics::Sync ? "time" : "steps";
  const Interval cases_dl = wilson_interval(pairing.deadlock_cases, pairing.cases);
  j["cases"] = {{"cases", pairing.cases},
                {"deadlock_cases", pairing.deadlock_cases},
                {"deadlock_cases_ci95", {cases_dl.low, cases_dl.high}}};
  if (plan.strategies.size() > 1)
    lines.push_back(fmt::format(
        "cases: {}, of which {} with the paper's deadlock under some set ({:.1f}%, 95% CI "
        "{:.1f}-{:.1f}%)",
        pairing.cases, pairing.deadlock_cases, percent(pairing.deadlock_cases, pairing.cases),
        100 * cases_dl.low, 100 * cases_dl.high));
  nlohmann::json paired = nlohmann::json::array();
  const auto first = std::string(plan.strategies.front().table.name);
  for (std::size_t k = 1; k < plan.strategies.size(); ++k) {
    const auto name = std::string(plan.strategies[k].table.name);
    for (int kind = 0; kind < 2; ++kind) {
      const PairedDifferences& d = pairing.by_set[k][kind];
      const char* cases = kind == 0 ? "without a deadlock" : "with a deadlock";
      if (d.cases() == 0) continue;
      const Interval ci = d.mean_interval();
      // The sign test's question: of the cases where the two differ, how often is it faster?
      const Interval share = wilson_interval(d.b_less(), d.b_less() + d.b_more());
      paired.push_back({{"set", name},
                        {"against", first},
                        {"cases", kind == 0 ? "no_deadlock" : "deadlock"},
                        {"both_finished", d.cases()},
                        {"equal", d.equal()},
                        {"faster", d.b_less()},
                        {"slower", d.b_more()},
                        {"faster_share_ci95", {share.low, share.high}},
                        {"mean_percent", d.mean_percent()},
                        {"sd_percent", d.sd_percent()},
                        {"ci95_percent", {ci.low, ci.high}},
                        {"cases_to_resolve_3_percent", d.cases_to_resolve(3)}});
      lines.push_back(fmt::format(
          "paired {} against {}, {} cases {} (both finished): {} equal, {} faster, {} slower "
          "(faster in {:.1f}% of the others, 95% CI {:.1f}-{:.1f}%); {} {:+.2f}% (95% CI {:+.2f} "
          "to {:+.2f}%, sd {:.2f}); cases to tell 3% from none: {}",
          name, first, d.cases(), cases, d.equal(), d.b_less(), d.b_more(),
          percent(d.b_less(), d.b_less() + d.b_more()), 100 * share.low, 100 * share.high, unit,
          d.mean_percent(), ci.low, ci.high, d.sd_percent(), d.cases_to_resolve(3)));
    }
  }
  if (!paired.empty()) j["paired"] = paired;
  j["traces"] = {{"dir", plan.req.out_dir},
                 {"written", traces.written},
                 {"bytes", traces.bytes},
                 {"max_traces", plan.req.max_traces},
                 {"max_trace_bytes", plan.req.max_trace_bytes}};
  if (const auto& u = traces.unwritten)  // The first that would pass the cap; none tried after.
    j["traces"]["not_written"] = {{"point", u->point},
                                  {"run", u->run},
                                  {"strategy", plan.strategies[u->strategy].table.name},
                                  {"property", u->property},
                                  {"steps", u->steps},
                                  {"why", "max_trace_bytes"}};
  if (plan.req.json) {
    out << j.dump() << "\n";
    return;
  }
  out << fmt::format("result: {}\n", result);
  if (!bound.empty())
    out << fmt::format("bound: {}, {} of {} runs done\n", bound, runs,
                       plan.source.points() * plan.req.runs * plan.strategies.size());
  out << fmt::format("checked: {}\n", fmt::join(plan.selection.groups, ","));
  if (!plan.selection.not_checked.empty())
    out << fmt::format("not checked: {}\n", fmt::join(plan.selection.not_checked, ","));
  out << fmt::format("semantics: {}\n", plan.req.semantics);
  if (plan.semantics == model::Semantics::Sync && plan.req.latency > 1)
    out << fmt::format("latency: {}\n", plan.req.latency);
  out << fmt::format("readings: {}\n", config::readings_text(plan.readings));
  if (plan.source.scenario) {
    out << fmt::format("scenario: {}\n", plan.source.scenario->name);
  } else {
    std::vector<std::string> pts;
    for (const auto& [n, m] : sizes) pts.push_back(fmt::format("N={} M={}", n, m));
    out << fmt::format("random family: {} ({} points: {})\n", plan.source.family.name, sizes.size(),
                       fmt::join(pts, ", "));
  }
  out << fmt::format("runs: {} ({} per point and strategy set), seed {}, {} draws\n", runs,
                     plan.req.runs, plan.req.seed, plan.req.draws);
  for (const auto& l : lines) out << l << "\n";
  out << fmt::format("threads: {}\nseconds: {:.3f}\n", threads, seconds);
  if (violated > 0)
    out << fmt::format(
        "traces: {} of {} violating runs, {}, in {} (replay each with 'sortcheck replay'; "
        "--max-traces and --max-trace-bytes set how many)\n",
        traces.written, violated, megabytes(traces.bytes), plan.req.out_dir);
  if (const auto& u = traces.unwritten)
    out << fmt::format(
        "traces not written: run {} of point {} under {} ({}, {} steps) would pass "
        "--max-trace-bytes {}, and no later one was tried\n",
        u->run, u->point, plan.strategies[u->strategy].table.name, u->property, u->steps,
        megabytes(plan.req.max_trace_bytes));
  out << "note: random runs show violations; finding none is evidence, not proof\n";
}

/// The runs' records as they end, taken in (point, run, set) order whatever the thread
/// count: each case's traces (the first --max-traces violating runs), CSV rows and tallies,
/// then nothing kept. A case that ends early waits in a buffer for those before it; a worker
/// starts no case more than `window` past the first one not taken in, so the buffer stays
/// bounded however long one run takes.
class Results {
 public:
  Results(const Plan& plan, unsigned threads)
      : plan_(plan),
        window_(std::max<std::uint64_t>(1024, 8 * std::uint64_t{threads})),
        tallies_(plan.strategies.size()),
        pairing_(plan.strategies.size()) {
    if (plan.req.csv_file.empty()) return;
    try {
      csv_.emplace(plan.req.csv_file);
    } catch (const checker::OutputError& e) {
      throw UsageError(e.what());
    }
    rows_ = csv_header();
  }

  /// Waits until case `c` may start; false if the runs were stopped (memory, an error).
  [[nodiscard]] bool wait_for_room(std::uint64_t c) {
    std::unique_lock lock(mutex_);
    room_.wait(lock, [&] { return c < next_ + window_ || halted_; });
    return !halted_;
  }
  /// Case `c`'s records (none if it did not run), taken in with those before it.
  void take(std::uint64_t c, std::vector<RunRecord> records) {
    const std::lock_guard lock(mutex_);
    try {
      pending_.emplace(c, std::move(records));
      while (!pending_.empty() && pending_.begin()->first == next_) {
        for (RunRecord& rec : pending_.begin()->second) take_in(rec);
        if (pending_.begin()->second.size() == plan_.strategies.size())
          pairing_.add(pending_.begin()->second);
        pending_.erase(pending_.begin());
        ++next_;
      }
    } catch (const std::bad_alloc&) {
      if (bound_.empty()) bound_ = "memory";
      halted_ = true;
    } catch (...) {  // A trace or the CSV cannot be written: rethrown after the runs.
      if (!error_) error_ = std::current_exception();
      halted_ = true;
    }
    room_.notify_all();
  }
  /// No case starts after this: `bound` names why (std::bad_alloc: "memory").
  void halt(const char* why) {
    const std::lock_guard lock(mutex_);
    if (bound_.empty()) bound_ = why;
    halted_ = true;
    room_.notify_all();
  }
  /// Run of case `c` under set `k` raised `what`: an internal error, the first in case order.
  void fail(std::uint64_t c, std::size_t k, const std::string& what) {
    const std::lock_guard lock(mutex_);
    if (!failure_ || std::pair(c, k) < std::pair(failure_->c, failure_->k))
      failure_ = Failure{c, k, what};
    halted_ = true;
    room_.notify_all();
  }

  [[nodiscard]] bool halted() {
    const std::lock_guard lock(mutex_);
    return halted_;
  }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }
  [[nodiscard]] bool internal_error() const { return failure_.has_value(); }
  /// The failed run, its seed and the exception's message.
  [[nodiscard]] std::string internal_error_text() const {
    const std::uint64_t p = failure_->c / plan_.req.runs, r = failure_->c % plan_.req.runs;
    return fmt::format("run {} of point {} under --strategy {}, drawn from --seed {}, raised: {}",
                       r, p, plan_.strategies[failure_->k].table.name, plan_.req.seed,
                       failure_->what);
  }
  [[nodiscard]] const std::string& bound() const { return bound_; }
  [[nodiscard]] const std::vector<Tally>& tallies() const { return tallies_; }
  [[nodiscard]] const Pairing& pairing() const { return pairing_; }
  /// The traces written, their bytes, and the one that would have passed the cap.
  [[nodiscard]] Traces traces() const { return {traces_, trace_bytes_, unwritten_}; }
  /// While a trace is written: "writing trace 2/10, 35.1 MB"; else "".
  [[nodiscard]] std::string writing() const {
    const std::uint64_t k = writing_;
    return k == 0 ? std::string()
                  : fmt::format("writing trace {}/{}, {}", k, plan_.req.max_traces,
                                megabytes(trace_bytes_));
  }
  /// Writes the rows not yet written and completes the CSV file.
  void commit_csv() {
    if (!csv_) return;
    try {
      csv_->write(rows_);
      csv_->commit();
    } catch (const checker::OutputError& e) {
      throw UsageError(e.what());
    }
  }

 private:
  void take_in(RunRecord& rec) {
    if (rec.end == checker::RunEnd::Violated && traces_ < plan_.req.max_traces && !unwritten_) {
      const model::Scenario scenario = scenario_of(plan_, rec.point, rec.run);
      const auto m = model_of(plan_, scenario, rec.strategy);
      RunRecord again = rec;
      const RunResult run = run_of(plan_, m, again);
      if (again.steps != rec.steps || again.property != rec.property)
        throw std::logic_error("a simulated run did not repeat from its seed");
      writing_ = traces_ + 1;
      const auto file = write_trace(plan_, m, scenario, run, rec,
                                    plan_.req.max_trace_bytes - trace_bytes_, trace_bytes_);
      writing_ = 0;
      if (file) {
        rec.trace = *file;
        ++traces_;
      } else {
        unwritten_ = Unwritten{rec.point, rec.run, rec.strategy, rec.steps, rec.property};
      }
    }
    tallies_[rec.strategy].add(rec);
    if (!csv_) return;
    rows_ += csv_row(plan_, rec);
    if (rows_.size() < (1u << 16)) return;
    try {
      csv_->write(rows_);
    } catch (const checker::OutputError& e) {
      throw UsageError(e.what());
    }
    rows_.clear();
  }

  struct Failure {
    std::uint64_t c;
    std::size_t k;
    std::string what;
  };
  const Plan& plan_;
  std::uint64_t window_;
  std::mutex mutex_;
  std::condition_variable room_;
  std::map<std::uint64_t, std::vector<RunRecord>> pending_;
  std::uint64_t next_ = 0;  ///< The first case not taken in.
  bool halted_ = false;
  std::string bound_;
  std::optional<Failure> failure_;
  std::exception_ptr error_;
  std::vector<Tally> tallies_;
  Pairing pairing_;
  std::uint64_t traces_ = 0;  ///< Written.
  /// Bytes written into --out, read by the progress line as they grow.
  std::atomic<std::uint64_t> trace_bytes_{0};
  std::atomic<std::uint64_t> writing_{0};  ///< The trace being written (1, 2, ...), 0 if none.
  std::optional<Unwritten> unwritten_;
  std::optional<checker::OutputFile> csv_;
  std::string rows_;  ///< CSV rows not yet written.
};

[[nodiscard]] int simulate(const SimulateRequest& req, std::ostream& out, std::ostream& err,
                           std::span<const model::StrategyTable> extra) {
  const auto command_start = std::chrono::steady_clock::now();  // "seconds" is wall time.
  Plan plan{.req = req, .source = load_source(req.input)};
  if (!(req.time_limit >= 0 && req.time_limit <= 1e9))  // Also NaN.
    throw UsageError("--time-limit must be between 0 and 1e9 seconds");
  if (req.runs < 1 || req.runs >= max_runs)
    throw UsageError(fmt::format("--runs must be between 1 and {}", max_runs - 1));
  check_seed(req.seed);
  const unsigned wanted = config::thread_count(req.threads);  // Before any thread starts.
  check_outputs({{"--csv", req.csv_file}}, {req.input});
  check_output_dir("--out", req.out_dir);
  // Each strategy set keeps its stream whatever else is selected (registry order, then extra).
  std::vector<std::string> names;
  for (const auto& item : req.strategies) {
    for (std::size_t start = 0; start <= item.size();) {
      const std::size_t comma = std::min(item.find(',', start), item.size());
      names.push_back(item.substr(start, comma - start));
      start = comma + 1;
    }
  }
  if (std::find(names.begin(), names.end(), "all") != names.end()) {
    names.clear();
    for (const auto& t : model::AllStrategySets::tables) names.emplace_back(t.name);
  }
  for (const auto& name : names) {
    const model::StrategyTable t = config::strategy_named(name, extra);
    const std::uint64_t index = set_index(t.name, extra);
    if (std::any_of(plan.strategies.begin(), plan.strategies.end(),
                    [&](const Strategy& s) { return s.table.name == t.name; }))
      throw UsageError(fmt::format("--strategy {} is named twice", name));
    if (index + 1 >= 16) throw UsageError("too many strategy sets for one simulation");
    plan.strategies.push_back({t, req.draws == "common" ? 1 : index + 1, std::nullopt});
  }
  // One configuration per set, on the first scenario; then every point's first scenario
  // builds a model per set: bad readings and scenarios fail here, once, with exit 2, not
  // inside a worker.
  std::set<std::string> said;  // Notes, once each.
  for (Strategy& strategy : plan.strategies) {
    auto& c = strategy.config = config::configure(scenario_of(plan, 0, 0),
                                                  {.strategy = std::string(strategy.table.name),
                                                   .semantics = req.semantics,
                                                   .latency = req.latency,
                                                   .variants = req.variants,
                                                   .properties = req.properties},
                                                  extra);
    const auto& groups = c->selection.groups;
    if (std::find(groups.begin(), groups.end(), "termination") != groups.end()) {
      c->notes.emplace_back(
          "termination is a claim about every run; a random run cannot show it, not checked");
      c->selection.drop({"termination"});
    }
    for (const auto& note : c->notes)
      if (said.insert(note).second) err << "note: " << note << "\n";
  }
  const config::RunConfig& first = *plan.strategies.front().config;
  plan.semantics = first.model.semantics;
  plan.selection = first.selection;
  plan.readings = first.model.readings;
  std::vector<std::pair<int, int>> sizes;
  for (std::size_t p = 0; p < plan.source.points(); ++p) {
    const model::Scenario s = scenario_of(plan, p, 0);
    sizes.emplace_back(static_cast<int>(s.subareas.size()), static_cast<int>(s.objects.size()));
    for (std::size_t k = 0; k < plan.strategies.size(); ++k) {
      auto m = model_of(plan, s, k);
      if (plan.source.scenario) plan.fixed.push_back(std::move(m));
    }
  }

  const std::uint64_t cases = plan.source.points() * req.runs;
  const unsigned threads = worker_count(wanted, cases);
  const std::uint64_t runs = cases * plan.strategies.size();
  std::atomic<std::uint64_t> done{0};
  if (req.progress)  // Said before it starts: --strategy all multiplies the runs.
    err << fmt::format("simulate: {} runs ({} cases x {} strategy sets), {} threads\n", runs, cases,
                       plan.strategies.size(), threads);
  const auto deadline =
      command_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(req.time_limit));
  const ProgressBar bar(req.progress, runs);
  Results results(plan, threads);
  {
    // Until the last case is taken in: traces are written as their cases are, after the
    // last run has ended too.
    std::jthread ticker([&](const std::stop_token& stop) {
      std::mutex m;
      std::condition_variable_any tick;
      std::unique_lock lock(m);
      while (!stop.stop_requested()) {
        bar.show(done.load(), results.writing());
        (void)tick.wait_for(lock, stop, std::chrono::milliseconds(200), [] { return false; });
      }
    });
    // Thrown by a job once the runs are stopped, so that for_jobs hands out no more.
    struct Halted {};
    try {
      for_jobs(cases, threads, [&](std::uint64_t c) {
        if (!results.wait_for_room(c)) {
          results.take(c, {});
          throw Halted{};
        }
        // An interrupt: the runs not begun are not run; the summary covers those that were.
        if (checker::interrupted()) return results.take(c, {});
        if (req.time_limit > 0 && std::chrono::steady_clock::now() >= deadline) {
          results.halt("time-limit");
          results.take(c, {});
          throw Halted{};
        }
        const std::uint64_t p = c / req.runs, r = c % req.runs;
        std::vector<RunRecord> records;
        std::size_t k = 0;
        try {
          const model::Scenario scenario = scenario_of(plan, p, r);
          for (; k < plan.strategies.size(); ++k)
            records.push_back(simulate_one(plan, scenario, p, r, k));
        } catch (const std::bad_alloc&) {
          records.clear();
          results.halt("memory");
        } catch (const std::exception& e) {
          records.clear();
          results.fail(c, k, e.what());
        } catch (...) {
          records.clear();
          results.fail(c, k, "an exception of unknown type");
        }
        done.fetch_add(records.size());
        results.take(c, std::move(records));
        if (results.halted()) throw Halted{};
      });
    } catch (const Halted&) {
    }
  }  // The ticker stops and joins here.
  const Traces traces = results.traces();
  bar.show(done.load(), traces.written == 0 ? std::string()
                                            : fmt::format("{} traces, {}", traces.written,
                                                          megabytes(traces.bytes)));
  bar.finish();
  if (traces.unwritten) {  // Said whatever --quiet and --json say: never a silent cut.
    const Unwritten& u = *traces.unwritten;
    err << fmt::format(
        "simulate: the trace of run {} of point {} under {} ({}, {} steps) would pass "
        "--max-trace-bytes {} ({} left): not written, nor any later one (raise "
        "--max-trace-bytes to have it)\n",
        u.run, u.point, plan.strategies[u.strategy].table.name, u.property, u.steps,
        megabytes(req.max_trace_bytes), megabytes(req.max_trace_bytes - traces.bytes));
  }
  results.rethrow();
  if (results.internal_error()) {
    err << "sortcheck: internal error (a defect of sortcheck, not of the input): "
        << results.internal_error_text() << "\n";
    return exit_internal;
  }
  results.commit_csv();
  // The command's wall time, traces and files written included.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - command_start).count();
  std::string bound = results.bound();
  if (bound.empty() && checker::interrupted()) bound = "interrupted";
  print_summary(out, plan, results.tallies(), results.pairing(), traces, sizes, seconds, threads,
                bound);
  std::uint64_t violated = 0, cut = 0;
  for (const Tally& t : results.tallies()) {
    violated += t.violated;
    cut += t.cut;
  }
  return violated > 0 ? exit_violated : cut > 0 || !bound.empty() ? exit_incomplete : exit_holds;
}

[[nodiscard]] int generate(const GenerateRequest& req, std::ostream& out) {
  const std::string text = read_file(req.input);
  if (config::file_kind(text) != config::FileKind::RandomFamily)
    throw UsageError(req.input + ": not a random family (it needs a [generate] table)");
  const config::RandomFamily family = config::parse_random_family(text, req.input);
  if (req.count < 1 || req.count >= max_runs)
    throw UsageError(fmt::format("--count must be between 1 and {}", max_runs - 1));
  check_seed(req.seed);
  std::filesystem::create_directories(req.out_dir);
  for (std::size_t p = 0; p < family.points.size(); ++p)
    for (std::uint64_t r = 0; r < req.count; ++r) {
      const model::Scenario s = drawn(family, req.seed, p, r);
      const std::string file = fmt::format("{}/{}.toml", req.out_dir, s.name);
      write_file(file,
                 config::scenario_toml(s, fmt::format("drawn by sortcheck generate {} --seed {}: "
                                                      "point {} run {}, as simulate draws it",
                                                      req.input, req.seed, p, r)));
      out << file << "\n";
    }
  return exit_holds;
}

/// Runs `body`, turning bad input into exit 2 with a message.
template <class Body>
[[nodiscard]] int guarded(const std::string& input, std::ostream& err, Body&& body) {
  try {
    return body();
  } catch (const config::ScenarioError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const UsageError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    err << "sortcheck: " << input << ": " << e.what() << "\n";
  } catch (const std::filesystem::filesystem_error& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::bad_alloc&) {
    err << "sortcheck: out of memory (std::bad_alloc) before the runs could end\n";
    return exit_incomplete;
  } catch (const std::exception& e) {
    err << "sortcheck: internal error (a defect of sortcheck, not of the input): " << e.what()
        << "\n";
    return exit_internal;
  }
  return exit_usage;
}

}  // namespace

int run_simulate(const SimulateRequest& request, std::ostream& out, std::ostream& err,
                 std::span<const model::StrategyTable> extra) {
  return guarded(request.input, err, [&] { return simulate(request, out, err, extra); });
}

int run_generate(const GenerateRequest& request, std::ostream& out, std::ostream& err) {
  return guarded(request.input, err, [&] { return generate(request, out); });
}

}  // namespace sortcheck::cli
