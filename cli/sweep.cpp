#include "cli/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "checker/explorer.hpp"
#include "cli/commands.hpp"
#include "cli/family.hpp"
#include "cli/scenario_file.hpp"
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
  std::size_t reading = 0;  ///< Index into Family::readings.
  std::size_t checked = 0, failing = 0, incomplete = 0;
  std::uint64_t states = 0;
  double seconds = 0;
  std::optional<std::size_t> smallest;  ///< Index of the first (smallest) failing scenario.
  std::string file;                     ///< Where it was written.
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
[[nodiscard]] std::string claims_by_reading(const Family& family, const std::vector<Cell>& cells,
                                            Label label) {
  std::string out = "claims by reading:\n";
  for (const auto& s : family.strategies)
    for (const auto& p : family.properties) {
      std::vector<std::string> holds, fails, open;
      for (const Cell& c : cells) {
        if (c.strategy != s || c.property != p) continue;
        auto& into = c.verdict() == Verdict::Holds       ? holds
                     : c.verdict() == Verdict::Violated ? fails
                                                        : open;
        into.push_back(label(c));
      }
      out += fmt::format("- {} {}: holds under {}", s, p,
                         holds.empty() ? std::string("none") : fmt::format("{}", fmt::join(holds, "; ")));
      if (!fails.empty()) out += fmt::format("; violated under {}", fmt::join(fails, "; "));
      if (!open.empty()) out += fmt::format("; incomplete under {}", fmt::join(open, "; "));
      out += "\n";
    }
  return out;
}

[[nodiscard]] int sweep(const SweepRequest& req, std::ostream& out, std::ostream& err) {
  const Family family = load_family(req.family);
  const auto scenarios = scenarios_of(family);
  const auto semantics =
      family.semantics == "sync" ? model::Semantics::Sync : model::Semantics::Async;
  std::vector<Cell> cells;
  std::vector<properties::Selection> selections;
  for (const auto& s : family.strategies)
    for (const auto& p : family.properties)
      for (std::size_t r = 0; r < family.readings.size(); ++r) {
        cells.push_back({.strategy = s, .property = p, .reading = r});
        selections.push_back(properties::select(p));
        if (semantics == model::Semantics::Async && !selections.back().sync_only().empty())
          throw std::invalid_argument(
              fmt::format("{}: property {} does not apply under async", req.family, p));
      }
  const std::size_t total = scenarios.size() * cells.size();
  const auto start = Clock::now();
  auto last = start;
  std::size_t done = 0;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const model::World world(scenarios[i]);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      Cell& cell = cells[c];
      const auto& sel = selections[c];
      const model::ObjectSortingModel m(
          world, *model::find_strategy(cell.strategy),
          {.semantics = semantics,
           .latency = family.latency,
           .readings = family.readings[cell.reading].readings,
           .monitors = sel.needs_monitors()});
      const auto r = checker::explore(m, std::span<const properties::Property>(sel.properties),
                                      {.max_states = family.max_states});
      ++cell.checked;
      cell.states += r.stats.states;
      cell.seconds += r.stats.seconds;
      if (r.verdict == Verdict::Incomplete) ++cell.incomplete;
      if (r.verdict == Verdict::Violated && cell.failing++ == 0) cell.smallest = i;
      const auto now = Clock::now();
      if (req.progress && now - last >= std::chrono::seconds(1)) {
        last = now;
        const double secs = std::chrono::duration<double>(now - start).count();
        err << fmt::format(
            "sweep: scenario {}/{}, {}/{} checks ({:.0f}%), {} elapsed, ETA {}\n", i + 1,
            scenarios.size(), done + 1, total,
            100.0 * static_cast<double>(done + 1) / static_cast<double>(total), duration(secs),
            duration(secs / static_cast<double>(done + 1) * static_cast<double>(total - done - 1)));
        err.flush();
      }
      ++done;
    }
  }
  const bool axis = family.readings.size() > 1;  // A readings axis: one more column.
  // The smallest failing scenario of every failing cell, as a file `check` reproduces.
  for (Cell& cell : cells) {
    if (!cell.smallest) continue;
    std::filesystem::create_directories(req.out_dir);
    model::Scenario s = scenarios[*cell.smallest];
    s.readings = family.readings[cell.reading].readings;  // The file keeps its reading.
    cell.file = (std::filesystem::path(req.out_dir) /
                 fmt::format("{}.{}.{}{}.toml", family.name, cell.strategy, cell.property,
                             axis ? fmt::format(".r{}", cell.reading + 1) : ""))
                    .string();
    const std::string cmd = fmt::format(
        "sortcheck check {} --strategy {} --semantics {}{} --property {}", cell.file, cell.strategy,
        family.semantics, family.latency > 1 ? fmt::format(" --latency {}", family.latency) : "",
        cell.property);
    std::ofstream file(cell.file, std::ios::binary);
    file << "# The smallest scenario of family " << family.name << " on which " << cell.property
         << " fails under " << cell.strategy << ". Reproduce:\n#   " << cmd << "\n"
         << scenario_toml(s, "smallest failing scenario of " + family.name + ": " + cmd);
    if (!file) throw std::runtime_error(cell.file + ": cannot write");
  }

  const double secs = std::chrono::duration<double>(Clock::now() - start).count();
  bool violated = false, incomplete = false;
  nlohmann::json rows = nlohmann::json::array();
  std::string table = fmt::format(
      "family {}: {} scenarios ({} objects, n_i {}..{}, to {}), {}{}, {} checks in {}\n\n",
      family.name, scenarios.size(), fmt::join(family.object_counts, " or "), family.need_min,
      family.need_max, model::cell_name(family.to), family.semantics,
      family.latency > 1 ? fmt::format(" latency {}", family.latency) : "", total, duration(secs));
  table += fmt::format(
      "| strategy | property | {}result | scenarios | failing | incomplete | states | seconds | "
      "smallest failing |\n",
      axis ? "reading | " : "");
  table += axis ? "|---|---|---|---|---|---|---|---|---|---|\n" : "|---|---|---|---|---|---|---|---|---|\n";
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
         {"result", checker::verdict_name(c.verdict())},
         {"scenarios", c.checked},
         {"failing", c.failing},
         {"incomplete", c.incomplete},
         {"states", c.states},
         {"seconds", c.seconds},
         {"smallest_failing", c.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.file)}});
  }
  const char* result = violated ? "violated" : incomplete ? "incomplete" : "holds";
  if (req.json) {
    out << nlohmann::json{{"family", family.name},
                          {"result", result},
                          {"scenarios", scenarios.size()},
                          {"seconds", secs},
                          {"cells", rows}}
               .dump()
        << "\n";
  } else {
    out << table;
    if (axis) out << "\n" << claims_by_reading(family, cells, label);
    out << "\nresult: " << result << "\n";
  }
  return violated ? exit_violated : incomplete ? exit_incomplete : exit_holds;
}

}  // namespace

int run_sweep(const SweepRequest& request, std::ostream& out, std::ostream& err) {
  try {
    return sweep(request, out, err);
  } catch (const ScenarioError& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    err << "sortcheck: " << e.what() << "\n";
  } catch (const std::runtime_error& e) {
    err << "sortcheck: " << e.what() << "\n";
  }
  return exit_usage;
}

}  // namespace sortcheck::cli
