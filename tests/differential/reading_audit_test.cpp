/// The audit of the coarse readings against the fine model (issue 22; docs/findings.md
/// "Coarse readings against the fine model"). On small random scenarios of 3 or 4 agents
/// under async, for every strategy set and the properties safety,stuck,termination, the
/// fine model (default readings, the default reduction) and each coarse reading that
/// applies (`delivery=inbox`; `detection=ideal` under `detection`) are searched, each with
/// a state bound. Where both end with a verdict they are compared.
///
/// A coarse reading's runs should be among the fine model's, so it may miss a fine
/// violation (a difference, listed, not a failure), but a property the fine model's
/// complete search holds must hold under it: a coarse-only violation fails the test, as
/// does a counterexample that does not replay, or an exception. A bounded search skips its
/// cell; where only the fine search is bounded, the coarse verdict is still counted (and
/// its counterexample replayed).
///
/// SORTCHECK_AUDIT_SEED, SORTCHECK_AUDIT_COUNT (scenarios of 3-4 agents), or one scenario
/// file: SORTCHECK_AUDIT_FILE; SORTCHECK_AUDIT_STATES, the bound; SORTCHECK_AUDIT_SETS, a
/// comma list of strategy sets; SORTCHECK_AUDIT_VERBOSE prints every cell. Differences are
/// written to reading_audit/ in this test's build folder.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "config/scenario_file.hpp"
#include "model/strategies/registry.hpp"
#include "properties/catalogue.hpp"
#include "tests/differential/checks.hpp"
#include "tests/differential/small_scenarios.hpp"

namespace sortcheck::differential {
namespace {

using checker::CheckResult;
using checker::Verdict;

// Release: some 8 s of one core (SORTCHECK_AUDIT_COUNT=400 for the findings). The sanitizers' Debug build runs about ten times slower.
#if defined(NDEBUG) && !SORTCHECK_DIFF_SANITIZED
constexpr std::uint64_t default_count = 8;
constexpr std::uint64_t default_budget = 200'000;  // States per search.
#else
constexpr std::uint64_t default_count = 3;
constexpr std::uint64_t default_budget = 20'000;
#endif
constexpr std::uint64_t default_seed = 22;
constexpr const char* group = "safety,stuck,termination";
const std::uint64_t budget = env_number("SORTCHECK_AUDIT_STATES", default_budget);

/// A coarse reading and whether it applies only to `--strategy detection`.
struct Coarse {
  const char* variant;
  bool detection_only;
};
constexpr Coarse coarse_readings[] = {{"delivery=inbox", false}, {"detection=ideal", true}};

/// A search's result, or the exception it ended on.
struct Outcome {
  CheckResult result;
  std::string exception;
};

[[nodiscard]] std::string verdict_text(const Outcome& o) {
  if (!o.exception.empty()) return "exception: " + o.exception;
  const auto& r = o.result;
  std::string out = checker::verdict_name(r.verdict);
  if (!r.property.empty()) out += " " + r.property;
  if (r.stop != checker::Stop::None) out += std::string(" (") + checker::stop_name(r.stop) + ")";
  if (!r.detail.empty() && r.verdict == Verdict::Incomplete) out += " [" + r.detail + "]";
  return out;
}

[[nodiscard]] bool failed_inside(const Outcome& o) {
  return !o.exception.empty() || o.result.stop == checker::Stop::InternalError ||
         o.result.stop == checker::Stop::OutOfMemory;
}

/// A model built from the settings, and a search of it.
struct Searched {
  config::RunConfig config;
  model::ObjectSortingModel model;
  Outcome outcome;
};

[[nodiscard]] Searched search(const model::Scenario& scenario, const std::string& strategy,
                              const char* variant) {
  config::RunSettings settings{
      .strategy = strategy, .semantics = "async", .properties = group, .max_states = budget};
  if (variant != nullptr) settings.variants.emplace_back(variant);
  auto config = config::configure(scenario, settings);
  auto model = config.build();
  Outcome o;
  try {
    o.result = checker::explore(model, config.properties(), config.search);
  } catch (const std::exception& e) {
    o.exception = e.what();
  } catch (...) {
    o.exception = "an exception of unknown type";
  }
  return {std::move(config), std::move(model), std::move(o)};
}

/// How a coarse verdict stands to the fine one.
enum class Comparison {
  Same,           ///< Nothing known differs.
  Differs,        ///< A property violated in the fine model holds under the coarse reading.
  OtherProperty,  ///< Both violated, different properties met first: neither verdict decides.
  Inconsistent,   ///< A property the fine model holds is violated under the coarse reading.
};

[[nodiscard]] bool terminates(const std::string& property) {
  const auto* p = properties::find(property);
  return p != nullptr && p->expectation == checker::Expectation::Terminates;
}

/// Compares two verdicts (neither incomplete). What one result says of each property:
/// `holds`, every property holds; a termination violation (judged on the whole graph),
/// every other property holds; another violation, that property fails, the rest unknown.
[[nodiscard]] Comparison compare(const CheckResult& fine, const CheckResult& coarse) {
  const bool fine_holds = fine.verdict == Verdict::Holds;
  const bool coarse_holds = coarse.verdict == Verdict::Holds;
  if (fine_holds) return coarse_holds ? Comparison::Same : Comparison::Inconsistent;
  if (coarse_holds) return Comparison::Differs;
  if (fine.property == coarse.property) return Comparison::Same;
  if (terminates(fine.property)) return Comparison::Inconsistent;  // Coarse: a safety/stuck.
  if (terminates(coarse.property)) return Comparison::Differs;     // Fine's property holds.
  return Comparison::OtherProperty;
}

/// One (scenario, set, reading) compared.
struct Cell {
  std::string scenario, strategy, reading;
  std::uint64_t index = 0;
  std::string fine, coarse;  // Verdicts as text.
  Comparison comparison = Comparison::Same;
};

struct Tally {
  int scenarios = 0, compared = 0, skipped_coarse = 0, other_property = 0;
  /// Cells whose fine search was bounded, by the coarse verdict: a coarse violation is one
  /// of the fine model too (a run of the coarse reading is one of the fine model's).
  int fine_bounded_coarse_holds = 0, fine_bounded_coarse_violated = 0, both_bounded = 0;
  std::vector<Cell> differences;
};

[[nodiscard]] bool bounded(const Outcome& o) {
  return o.exception.empty() && o.result.verdict == Verdict::Incomplete && !failed_inside(o);
}

/// Checks `coarse` against `fine` (each searched); returns the problems, empty when the
/// cell is consistent, and sets `cell.comparison` where neither search is bounded.
[[nodiscard]] std::vector<std::string> audit_cell(const Searched& fine, const Searched& coarse,
                                                  Cell& cell) {
  std::vector<std::string> problems;
  for (const Searched* s : {&fine, &coarse}) {
    const char* which = s == &fine ? "fine" : "coarse";
    if (failed_inside(s->outcome)) {
      problems.push_back(std::string(which) + ": " + verdict_text(s->outcome));
      continue;
    }
    if (s->outcome.result.verdict != Verdict::Violated) continue;
    if (const auto why = counterexample_error(s->model, s->outcome.result); !why.empty())
      problems.push_back(std::string(which) + ": counterexample " + why);
  }
  cell.fine = verdict_text(fine.outcome);
  cell.coarse = verdict_text(coarse.outcome);
  if (!problems.empty() || bounded(fine.outcome) || bounded(coarse.outcome)) return problems;
  cell.comparison = compare(fine.outcome.result, coarse.outcome.result);
  if (cell.comparison == Comparison::Inconsistent)
    problems.push_back("a violation under the coarse reading only: fine " + cell.fine +
                       ", coarse " + cell.coarse);
  return problems;
}

std::string write_scenario(const std::string& toml, const std::string& name) {
  const std::filesystem::path dir = SORTCHECK_AUDIT_OUT_DIR;
  std::filesystem::create_directories(dir);
  const auto path = dir / (name + ".toml");
  std::ofstream(path) << toml;
  return path.string();
}

/// Every cell of one scenario (its file text `toml`).
void audit_scenario(const model::Scenario& scenario, const std::string& toml, std::uint64_t index,
                    Tally& tally) {
  ++tally.scenarios;
  const char* only = std::getenv("SORTCHECK_AUDIT_SETS");  // A comma list, else every set.
  for (const auto& table : model::AllStrategySets::tables) {
    const std::string strategy(table.name);
    if (only != nullptr && *only != '\0' &&
        ("," + std::string(only) + ",").find("," + strategy + ",") == std::string::npos)
      continue;
    std::vector<const Coarse*> readings;
    for (const Coarse& c : coarse_readings)
      if (!c.detection_only || strategy == "detection") readings.push_back(&c);
    const Searched fine = search(scenario, strategy, nullptr);
    for (const Coarse* c : readings) {
      Cell cell{scenario.name, strategy, c->variant, index, "", "", Comparison::Same};
      const std::string rerun = " --semantics async --strategy " + strategy + " --property " +
                                group + " --max-states " + std::to_string(budget);
      const Searched coarse = search(scenario, strategy, c->variant);
      if (std::getenv("SORTCHECK_AUDIT_VERBOSE") != nullptr)
        std::printf("%s %s %s: fine %s, %llu states; coarse %s, %llu states\n",
                    scenario.name.c_str(), strategy.c_str(), c->variant,
                    verdict_text(fine.outcome).c_str(),
                    static_cast<unsigned long long>(fine.outcome.result.stats.states),
                    verdict_text(coarse.outcome).c_str(),
                    static_cast<unsigned long long>(coarse.outcome.result.stats.states));
      const auto problems = audit_cell(fine, coarse, cell);
      if (!problems.empty()) {
        const std::string file = write_scenario(toml, scenario.name + "-" + strategy);
        std::string what;
        for (const auto& p : problems) what += "  " + p + "\n";
        ADD_FAILURE() << "reading audit: " << scenario.name << " (index " << index
                      << "), --strategy " << strategy << ", --variant " << c->variant << ":\n"
                      << what << "scenario (written to " << file << "):\n"
                      << toml << "rerun: sortcheck check " << file << rerun << " [--variant "
                      << c->variant << "]";
        continue;
      }
      if (bounded(fine.outcome)) {
        ++(bounded(coarse.outcome)                              ? tally.both_bounded
           : coarse.outcome.result.verdict == Verdict::Violated ? tally.fine_bounded_coarse_violated
                                                                : tally.fine_bounded_coarse_holds);
        continue;
      }
      if (bounded(coarse.outcome)) {
        ++tally.skipped_coarse;
        continue;
      }
      ++tally.compared;
      if (cell.comparison == Comparison::OtherProperty) ++tally.other_property;
      if (cell.comparison != Comparison::Differs) continue;
      const std::string file = write_scenario(toml, scenario.name);
      std::printf(
          "difference: %s (index %llu) --strategy %s --variant %s: fine %s, coarse %s\n"
          "  rerun: sortcheck check %s%s [--variant %s]\n%s",
          scenario.name.c_str(), static_cast<unsigned long long>(index), strategy.c_str(),
          c->variant, cell.fine.c_str(), cell.coarse.c_str(), file.c_str(), rerun.c_str(),
          c->variant, toml.c_str());
      std::fflush(stdout);
      tally.differences.push_back(std::move(cell));
    }
  }
}

TEST(ReadingAudit, CoarseReadingsAgainstTheFineModel) {
  Tally tally;
  if (const char* file = std::getenv("SORTCHECK_AUDIT_FILE"); file != nullptr && *file != '\0') {
    std::printf("reading audit: the scenario %s\n", file);
    std::ifstream in(file);
    audit_scenario(config::load_scenario(file), std::string(std::istreambuf_iterator<char>(in), {}),
                   0, tally);
  } else {
    const std::uint64_t seed = env_number("SORTCHECK_AUDIT_SEED", default_seed);
    const std::uint64_t count = env_number("SORTCHECK_AUDIT_COUNT", default_count);
    std::printf(
        "reading audit: SORTCHECK_AUDIT_SEED=%llu SORTCHECK_AUDIT_COUNT=%llu "
        "(scenarios of 3-4 agents), at most %llu states a search\n",
        static_cast<unsigned long long>(seed), static_cast<unsigned long long>(count),
        static_cast<unsigned long long>(budget));
    std::fflush(stdout);
    for (std::uint64_t i = 0; static_cast<std::uint64_t>(tally.scenarios) < count; ++i) {
      const auto generated = small_scenario(seed, i);
      if (generated.subareas.size() < 3) continue;  // The audit's scope: 3 or 4 agents.
      const std::string toml = scenario_file(generated, seed, i);
      audit_scenario(config::parse_scenario(toml, generated.name), toml, i, tally);
    }
  }
  const int fine_bounded =
      tally.fine_bounded_coarse_holds + tally.fine_bounded_coarse_violated + tally.both_bounded;
  std::printf(
      "reading audit: %d scenarios; cells (scenario, set, reading): %d compared, %d skipped "
      "(the fine search bounded: %d, of which the coarse holds %d, violated %d, bounded %d; "
      "only the coarse bounded: %d); %d differences, %d with other properties met first\n",
      tally.scenarios, tally.compared, fine_bounded + tally.skipped_coarse, fine_bounded,
      tally.fine_bounded_coarse_holds, tally.fine_bounded_coarse_violated, tally.both_bounded,
      tally.skipped_coarse, static_cast<int>(tally.differences.size()), tally.other_property);
  for (const Cell& d : tally.differences)
    std::printf("| %s | %llu | %s | %s | %s | %s |\n", d.scenario.c_str(),
                static_cast<unsigned long long>(d.index), d.strategy.c_str(), d.reading.c_str(),
                d.fine.c_str(), d.coarse.c_str());
}

// The audit can fail: the comparison flags a coarse-only violation.
TEST(ReadingAudit, ComparisonFlagsCoarseOnlyViolations) {
  const auto result = [](Verdict v, const char* property) {
    CheckResult r;
    r.verdict = v;
    r.property = property;
    return r;
  };
  const auto holds = result(Verdict::Holds, "");
  const auto stuck = result(Verdict::Violated, "stuck");
  const auto termination = result(Verdict::Violated, "termination");
  const auto safety = result(Verdict::Violated, "safety_channel_bound");
  EXPECT_EQ(compare(holds, holds), Comparison::Same);
  EXPECT_EQ(compare(holds, stuck), Comparison::Inconsistent);
  EXPECT_EQ(compare(holds, termination), Comparison::Inconsistent);
  EXPECT_EQ(compare(termination, stuck), Comparison::Inconsistent);
  EXPECT_EQ(compare(termination, termination), Comparison::Same);
  EXPECT_EQ(compare(termination, holds), Comparison::Differs);
  EXPECT_EQ(compare(stuck, holds), Comparison::Differs);
  EXPECT_EQ(compare(stuck, termination), Comparison::Differs);
  EXPECT_EQ(compare(stuck, stuck), Comparison::Same);
  EXPECT_EQ(compare(stuck, safety), Comparison::OtherProperty);
}

// And audit_cell, which the sweep runs, fails a real coarse violation against a fine
// `holds`, and a counterexample that does not replay.
TEST(ReadingAudit, CellFlagsCoarseOnlyViolationAndBrokenCounterexample) {
  // Two agents, each finding an object that needs both: base deadlocks (stuck).
  const auto s = config::parse_scenario(R"(
name = "two-large"
[area]
width = 2
height = 1
[[agent]]
subarea = [0, 0, 0, 0]
[[agent]]
subarea = [1, 0, 1, 0]
[[object]]
at = [0, 0]
to = [1, 0]
agents = 2
[[object]]
at = [1, 0]
to = [0, 0]
agents = 2
)",
                                        "two-large");
  const Searched coarse = search(s, "base", "delivery=inbox");
  ASSERT_EQ(coarse.outcome.result.verdict, Verdict::Violated) << verdict_text(coarse.outcome);
  Searched fine = search(s, "base", nullptr);
  ASSERT_NE(fine.outcome.result.verdict, Verdict::Incomplete);
  fine.outcome.result = CheckResult{};  // As if the fine model held.
  Cell cell;
  EXPECT_EQ(audit_cell(fine, coarse, cell).size(), 1U);
  EXPECT_EQ(cell.comparison, Comparison::Inconsistent);

  Searched broken = search(s, "base", "delivery=inbox");
  broken.outcome.result.path.push_back(1'000'000);  // No such action.
  Cell other;
  const auto problems = audit_cell(search(s, "base", nullptr), broken, other);
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_NE(problems[0].find("coarse: counterexample"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace sortcheck::differential
