#include "cli/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <string>

#include "checker/bounds.hpp"
#include "checker/explorer.hpp"
#include "cli/commands.hpp"
#include "cli/execute.hpp"
#include "cli/parallel.hpp"
#include "config/family.hpp"
#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "model/names.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"

namespace sortcheck::cli {

namespace {

using Clock = std::chrono::steady_clock;
using checker::Verdict;

/// One cell of the matrix: a strategy set and a property group over the whole family.
struct Cell {
  std::string strategy, property;
  std::size_t reading = 0;  ///< Index into config::Family::readings.
  checker::Reduction reduction = checker::Reduction::None;  ///< As configure() decided.
  std::uint64_t checked = 0, failing = 0, incomplete = 0;
  std::uint64_t states = 0;
  double seconds = 0;
  std::optional<std::uint64_t> smallest;  ///< Index of the first (smallest) failing scenario.
  std::string file;                       ///< Where it was written.
  [[nodiscard]] Verdict verdict() const {
    return failing > 0 ? Verdict::Violated : incomplete > 0 ? Verdict::Incomplete : Verdict::Holds;
  }
};

[[nodiscard]] std::string duration(double s) {
  const auto total = static_cast<long>(s + 0.5);
  return total >= 60 ? fmt::format("{}m{:02}s", total / 60, total % 60) : fmt::format("{}s", total);
}

/// For each strategy and claim, the readings under which it holds on the whole family.
template <class Label>
[[nodiscard]] std::string claims_by_reading(const config::Family& family,
                                            const std::vector<Cell>& cells, Label label) {
  std::string out = "claims by reading:\n";
  for (const auto& s : family.strategies)
    for (const auto& p : family.properties) {
      std::vector<std::string> holds, fails, open;
      for (const Cell& c : cells) {
        if (c.strategy != s || c.property != p) continue;
        auto& into = c.verdict() == Verdict::Holds      ? holds
                     : c.verdict() == Verdict::Violated ? fails
                                                        : open;
        into.push_back(label(c));
      }
      out += fmt::format(
          "- {} {}: holds under {}", s, p,
          holds.empty() ? std::string("none") : fmt::format("{}", fmt::join(holds, "; ")));
      if (!fails.empty()) out += fmt::format("; violated under {}", fmt::join(fails, "; "));
      if (!open.empty()) out += fmt::format("; incomplete under {}", fmt::join(open, "; "));
      out += "\n";
    }
  return out;
}

/// The command line's values over the family file's, checked as the file's are.
void override_family(config::Family& f, const SweepRequest& req) {
  if (!req.strategies.empty()) {
    for (const auto& s : req.strategies)
      if (!model::find_strategy(s))
        throw std::invalid_argument(fmt::format("--strategy: unknown strategy '{}' (expected {})",
                                                s, model::strategy_names()));
    f.strategies = req.strategies;
  }
  if (!req.properties.empty()) {
    for (const auto& p : req.properties) {
      try {
        (void)properties::select(p);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("--property: {}", e.what()));
      }
    }
    f.properties = req.properties;
  }
  if (req.semantics) f.semantics = *req.semantics;
  if (req.latency) f.latency = *req.latency;
  if (f.semantics == "async" && f.latency != 1)
    throw std::invalid_argument(
        req.latency ? std::string("--latency applies to --semantics sync only")
                    : fmt::format("--semantics async: the family's latency {} applies to sync "
                                  "only (add --latency 1)",
                                  f.latency));
  if (req.max_states) f.max_states = *req.max_states;
  if (req.time_limit) f.time_limit = *req.time_limit;
  if (req.sample) f.sample = *req.sample;
  if (req.seed) f.seed = *req.seed;
}

/// The scenarios a sweep checks: the whole family, each made from its index when a check
/// needs it (memory does not grow with the family), or a sample of it.
struct Plan {
  std::optional<config::FamilyScenarios> family;  ///< All of it; else `sample`.
  std::vector<model::Scenario> sample;
  std::uint64_t count = 0;            ///< The scenarios checked.
  std::optional<std::uint64_t> size;  ///< The family's; none: more than 2^64 - 1.
  bool sampled = false;               ///< A sample: a cell that holds holds on it only.
  [[nodiscard]] model::Scenario at(std::uint64_t i) const {
    return family ? (*family)[i] : sample[i];
  }
};

[[nodiscard]] Plan plan_of(const config::Family& f) {
  const auto size = config::family_size(f);
  // A sample as large as the family is the family: check all of it (the output says so).
  if (f.sample == 0 || (size && f.sample >= *size))
    return {.family = config::FamilyScenarios(f),
            .count = size.value_or(std::numeric_limits<std::uint64_t>::max()),
            .size = size};
  Plan plan{.sample = config::sample_of(f, f.sample, f.seed), .size = size, .sampled = true};
  plan.count = plan.sample.size();
  return plan;
}

/// The progress line on stderr, about once a second, from whichever worker passes by.
class Progress {
 public:
  Progress(std::ostream* err, std::uint64_t scenarios, std::uint64_t checks, unsigned threads)
      : err_(err), scenarios_(scenarios), checks_(checks), threads_(threads) {}

  /// A check of scenario `scenario` (0-based) is done.
  void done(std::uint64_t scenario) {
    const std::lock_guard lock(mutex_);
    ++done_;
    const auto now = Clock::now();
    if (err_ == nullptr || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - start_).count();
    const auto done = static_cast<double>(done_), total = static_cast<double>(checks_);
    *err_ << fmt::format(
        "sweep: scenario {}/{}, {}/{} checks ({:.0f}%) on {} thread{}, {} elapsed, ETA {}\n",
        scenario + 1, scenarios_, done_, checks_, 100.0 * done / total, threads_,
        threads_ == 1 ? "" : "s", duration(secs), duration(secs / done * (total - done)));
    err_->flush();
  }

 private:
  std::ostream* err_;
  std::uint64_t scenarios_, checks_, done_ = 0;
  unsigned threads_;
  Clock::time_point start_ = Clock::now(), last_ = start_;
  std::mutex mutex_;
};

/// What the family's size is called: N, or "more than 2^64 - 1".
[[nodiscard]] std::string size_name(const Plan& plan) {
  return plan.size ? fmt::format("{}", *plan.size)
                   : fmt::format("more than {}", std::numeric_limits<std::uint64_t>::max());
}

/// The text summary's line on sampling, "" when the family asked for none.
[[nodiscard]] std::string sample_line(const config::Family& f, const Plan& plan) {
  if (f.sample == 0) return "";
  if (!plan.sampled)
    return fmt::format(
        "sample: {} is not below the family's {} scenarios, so all of them were "
        "checked (seed {} not used)\n",
        f.sample, size_name(plan), f.seed);
  return fmt::format(
      "sampled: {} of {} scenarios (seed {}); holds means none of them fails, "
      "not that the family holds\n",
      plan.count, size_name(plan), f.seed);
}

/// JSON `sample`: what was asked and drawn, and what a cell that holds means then.
[[nodiscard]] nlohmann::json sample_json(const config::Family& f, const Plan& plan) {
  nlohmann::json j{{"requested", f.sample},
                   {"seed", f.seed},
                   {"of", plan.size ? nlohmann::json(*plan.size) : nlohmann::json(nullptr)}};
  if (!plan.size) j["of_more_than"] = std::numeric_limits<std::uint64_t>::max();
  j["holds_means"] = plan.sampled
                         ? fmt::format(
                               "no counterexample among the {} sampled scenarios, not that "
                               "the family holds",
                               plan.count)
                         : std::string(
                               "on every scenario of the family: the sample was not "
                               "smaller than the family, so all of them were checked");
  return j;
}

[[nodiscard]] int sweep(const SweepRequest& req, std::ostream& out, std::ostream& err) {
  const unsigned wanted = config::thread_count(req.threads);  // Before any thread starts.
  config::Family family = config::load_family(req.family);
  check_output_dir("--out", req.out_dir);
  override_family(family, req);
  if (req.seed && family.sample == 0)
    err << "note: --seed without a sample (--sample or family sample): every scenario is checked\n";
  Plan plan = plan_of(family);
  // One configuration per cell, validated before any check runs; each check on one thread.
  std::vector<Cell> cells;
  std::vector<config::RunConfig> configs;
  std::set<std::string> said;  // Notes, once each.
  for (const auto& s : family.strategies)
    for (const auto& p : family.properties)
      for (std::size_t r = 0; r < family.readings.size(); ++r) {
        cells.push_back({.strategy = s, .property = p, .reading = r});
        model::Scenario layout = family.layout;
        layout.readings = family.readings[r].readings;
        try {
          configs.push_back(config::configure(std::move(layout), {.strategy = s,
                                                                  .semantics = family.semantics,
                                                                  .latency = family.latency,
                                                                  .properties = p,
                                                                  .max_states = family.max_states,
                                                                  .time_limit = family.time_limit,
                                                                  .reduce = req.reduce}));
        } catch (const config::ConfigError& e) {
          throw UsageError(
              fmt::format("{}: {}", req.semantics ? "--semantics" : req.family, e.what()));
        }
        cells.back().reduction = configs.back().search.reduce;
        for (const auto& note : configs.back().notes)
          if (said.insert(note).second) err << "note: " << note << "\n";
      }
  // Past 2^64 - 1 checks, the first scenarios that fit (more than any sweep gets through).
  if (const auto most = std::numeric_limits<std::uint64_t>::max() / cells.size();
      !plan.sampled && (!plan.size || plan.count > most)) {
    plan.count = std::min(plan.count, most);
    err << fmt::format("note: the family has {} scenarios; this sweep checks the first {}\n",
                       size_name(plan), plan.count);
  }
  const std::uint64_t total = plan.count * cells.size();
  const unsigned threads = worker_count(wanted, total);
  const auto start = Clock::now();
  Progress progress(req.progress ? &err : nullptr, plan.count, total, threads);
  // Each check on one thread, the checks of the matrix `threads` at a time: scenario i under
  // cell c is job i * cells + c. Each is tallied into its cell as it ends, so that nothing
  // is kept per check; sums and the least failing index do not depend on the order checks
  // end in, so neither does the matrix (but for its timing).
  std::mutex tally;
  std::uint64_t done = 0;  // Checks ended (an interrupt leaves the rest undone).
  for_jobs(total, threads, [&](std::uint64_t j) {
    if (checker::interrupted()) return;  // SIGINT, SIGTERM: no new check starts.
    const std::uint64_t i = j / cells.size();
    const std::size_t c = j % cells.size();
    // Each counterexample replayed and confirmed (cli/execute.hpp) before it is counted.
    std::ostringstream no_notes;  // execute() writes only an audit's, and none runs.
    const auto r =
        execute(configs[c].build(plan.at(i)), configs[c], {.finishing_run = false}, no_notes)
            .result;
    {
      const std::lock_guard lock(tally);
      Cell& cell = cells[c];
      ++done;
      ++cell.checked;
      cell.states += r.stats.states;
      cell.seconds += r.stats.seconds;
      if (r.verdict == Verdict::Incomplete) ++cell.incomplete;
      if (r.verdict == Verdict::Violated) {
        ++cell.failing;
        cell.smallest = std::min(cell.smallest.value_or(i), i);  // The first in order.
      }
    }
    progress.done(i);
  });
  const bool interrupted = checker::interrupted();
  const bool axis = family.readings.size() > 1;  // A readings axis: one more column.
  // The smallest failing scenario of every failing cell, as a file `check` reproduces (after
  // an interrupt: the smallest found so far).
  for (Cell& cell : cells) {
    if (!cell.smallest) continue;
    std::filesystem::create_directories(req.out_dir);
    model::Scenario s = plan.at(*cell.smallest);
    s.readings = family.readings[cell.reading].readings;  // The file keeps its reading.
    cell.file = (std::filesystem::path(req.out_dir) /
                 fmt::format("{}.{}.{}{}.toml", family.name, cell.strategy, cell.property,
                             axis ? fmt::format(".r{}", cell.reading + 1) : ""))
                    .string();
    const std::string cmd = fmt::format(
        "sortcheck check {} --strategy {} --semantics {}{} --property {}", cell.file, cell.strategy,
        family.semantics, family.latency > 1 ? fmt::format(" --latency {}", family.latency) : "",
        cell.property);
    write_file(
        cell.file,
        fmt::format("# The smallest {}scenario of family {} on which {} fails under {}{}. "
                    "Reproduce:\n#   {}\n",
                    plan.sampled ? "sampled " : "", family.name, cell.property, cell.strategy,
                    interrupted ? " found before the interrupt" : "", cmd) +
            config::scenario_toml(s, "smallest failing scenario of " + family.name + ": " + cmd));
  }

  const double secs = std::chrono::duration<double>(Clock::now() - start).count();
  bool violated = false, incomplete = false;
  nlohmann::json rows = nlohmann::json::array();
  std::string table = fmt::format(
      "family {}: {} scenarios ({} objects, n_i {}..{}, to {}), {}{}, {} checks in {}\n",
      family.name, plan.count, fmt::join(family.object_counts, " or "), family.need_min,
      family.need_max, model::cell_name(family.to), family.semantics,
      family.latency > 1 ? fmt::format(" latency {}", family.latency) : "", total, duration(secs));
  table += sample_line(family, plan) + "\n";
  if (interrupted)
    table += fmt::format(
        "interrupted: {} of {} checks done; a failing scenario is the smallest found so far\n",
        done, total);
  table += fmt::format(
      "| strategy | property | {}result | scenarios | failing | incomplete | states | seconds | "
      "smallest failing |\n",
      axis ? "reading | " : "");
  table += axis ? "|---|---|---|---|---|---|---|---|---|---|\n"
                : "|---|---|---|---|---|---|---|---|---|\n";
  auto label = [&](const Cell& c) {
    const std::string& l = family.readings[c.reading].label;
    return l.empty() ? std::string("defaults") : l;
  };
  for (const Cell& c : cells) {
    violated = violated || c.verdict() == Verdict::Violated;
    incomplete = incomplete || c.verdict() == Verdict::Incomplete;
    table += fmt::format("| {} | {} | {}{} | {} | {} | {} | {} | {:.2f} | {} |\n", c.strategy,
                         c.property, axis ? label(c) + " | " : "",
                         checker::verdict_name(c.verdict()), c.checked, c.failing, c.incomplete,
                         c.states, c.seconds, c.file.empty() ? "-" : c.file);
    rows.push_back(
        {{"strategy", c.strategy},
         {"reading", label(c)},
         {"property", c.property},
         {"reduction", checker::reduction_name(c.reduction)},
         {"result", checker::verdict_name(c.verdict())},
         {"scenarios", c.checked},
         {"failing", c.failing},
         {"incomplete", c.incomplete},
         {"states", c.states},
         {"seconds", c.seconds},
         {"smallest_failing", c.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.file)}});
  }
  incomplete = incomplete || interrupted;
  const char* result = violated ? "violated" : incomplete ? "incomplete" : "holds";
  if (req.json) {
    nlohmann::json summary{{"family", family.name},   {"result", result}, {"scenarios", plan.count},
                           {"sampled", plan.sampled}, {"seconds", secs},  {"cells", rows}};
    if (family.sample != 0) summary["sample"] = sample_json(family, plan);
    if (interrupted) {
      summary["bound"] = "interrupted";
      summary["checks_done"] = done;
    }
    out << summary.dump() << "\n";
  } else {
    out << table;
    if (axis) out << "\n" << claims_by_reading(family, cells, label);
    out << "\nresult: " << result;
    // A counterexample in a sample is one in the family; "holds" is only about the sample.
    if (plan.sampled && !violated)
      out << fmt::format(" on the {} sampled scenarios only, not the family", plan.count);
    out << "\n";
  }
  return violated ? exit_violated : incomplete ? exit_incomplete : exit_holds;
}

}  // namespace

int run_sweep(const SweepRequest& request, std::ostream& out, std::ostream& err) {
  try {
    return sweep(request, out, err);
  } catch (const config::ScenarioError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::runtime_error& e) {
    err << "sortcheck: " << e.what() << "\n";
  }
  return exit_usage;
}

}  // namespace sortcheck::cli
