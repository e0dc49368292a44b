/// The differential test (docs/reduction.md "Differential test"): on small random
/// scenarios, for every strategy set under async and the property groups safety,stuck,
/// deadlock and termination, eight searches of one model must agree: unreduced and reduced
/// (por), each BFS on one thread, BFS on two, DFS, and BFS raced by a depth-first worker
/// (checker/race.hpp) whose counterexample, when it finds one, is the one reported. Verdicts agree;
/// every counterexample replays and fails its property; a complete search's counts agree where they
/// must (BFS on one or two threads and DFS, unreduced; BFS on one or two threads, reduced); an
/// exception is a failure. A bounded search counts its case as skipped.
///
/// Rerun a failure with the seed and count it printed (SORTCHECK_DIFF_SEED,
/// SORTCHECK_DIFF_COUNT), or one scenario file it wrote (SORTCHECK_DIFF_FILE).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "checker/explorer.hpp"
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

// Release: some 40 s of one core a strategy (detection's most). The sanitizers' Debug build
// runs about ten times slower: fewer scenarios, a smaller bound.
#if defined(NDEBUG) && !SORTCHECK_DIFF_SANITIZED
constexpr std::uint64_t default_count = 60;
constexpr std::uint64_t budget = 200'000;  // States per search.
#else
constexpr std::uint64_t default_count = 12;
constexpr std::uint64_t budget = 20'000;
#endif
constexpr std::uint64_t default_seed = 20;

/// One of the eight searches.
struct Search {
  const char* name;
  bool reduce;
  checker::SearchOrder order;
  unsigned threads;
  /// The counterexample race (checker/race.hpp), its worker's run first: a counterexample
  /// the worker finds is the one reported.
  bool race = false;
};
constexpr Search searches[] = {
    {"none bfs", false, checker::SearchOrder::Bfs, 1},
    {"none bfs 2 threads", false, checker::SearchOrder::Bfs, 2},
    {"none dfs", false, checker::SearchOrder::Dfs, 1},
    {"por bfs", true, checker::SearchOrder::Bfs, 1},
    {"por bfs 2 threads", true, checker::SearchOrder::Bfs, 2},
    {"por dfs", true, checker::SearchOrder::Dfs, 1},
    {"none race", false, checker::SearchOrder::Bfs, 2, true},
    {"por race", true, checker::SearchOrder::Bfs, 2, true},
};
constexpr std::size_t unreduced = 0, reduced = 3;  // The baselines of each kind.

/// A search's outcome, or the exception it ended on.
struct Outcome {
  CheckResult result;
  std::string exception;
};

[[nodiscard]] std::string describe(const Outcome& o) {
  if (!o.exception.empty()) return "exception: " + o.exception;
  const auto& r = o.result;
  std::ostringstream out;
  out << checker::verdict_name(r.verdict);
  if (!r.property.empty()) out << " " << r.property;
  if (r.stop != checker::Stop::None) out << " (" << checker::stop_name(r.stop) << ")";
  if (!r.detail.empty()) out << " [" << r.detail << "]";
  out << ", " << r.stats.seconds << " s, " << r.stats.states << " states, " << r.stats.transitions
      << " transitions, depth " << r.stats.depth << ", path " << r.path.size()
      << (r.stats.reduced ? ", reduced" : "")
      << (r.race && r.race->found_by == checker::Finder::Dfs ? ", the race's worker's" : "");
  return out.str();
}

/// An exception raised in the search, caught by it (`record_exception`, spelled out for
/// trees that predate the constant) or by us.
[[nodiscard]] bool failed_inside(const Outcome& o) {
  return !o.exception.empty() || o.result.stop == checker::Stop::InternalError ||
         o.result.stop == checker::Stop::OutOfMemory;
}

/// Two searches compared. `same_graph`: both search the same graph (unreduced, or reduced
/// by BFS), so a complete search gives the same counts; `same_levels`: both are BFS of it,
/// so they also reach the same depth and find equally short counterexamples (of a
/// property met during the search; the parallel BFS picks among one level's violations by
/// its own order, so the property may differ).
struct Pair {
  std::size_t a, b;
  bool same_graph, same_levels;
};
constexpr Pair pairs[] = {
    {0, 1, true, true},    // none: one thread or two
    {0, 2, true, false},   // none: BFS or DFS
    {0, 3, false, false},  // none or por
    {3, 4, true, true},    // por: one thread or two
    {3, 5, false, false},  // por: BFS or DFS (the cycle proviso depends on the order)
    // The race: the same verdict; a worker's counterexample need not be the shortest, and
    // its search was cancelled, so neither counts nor lengths compare.
    {0, 6, false, false},
    {3, 7, false, false},
};

/// The comparisons of one (scenario, strategy, property group).
class Case {
 public:
  Case(const model::Scenario& scenario, const std::string& strategy,
       const std::vector<std::string>& variants, const std::string& group)
      : config_(config::configure(scenario, {.strategy = strategy,
                                             .semantics = "async",
                                             .variants = variants,
                                             .properties = group,
                                             .max_states = budget})),
        model_(config_.build()),
        // Termination is judged on the whole graph, after the search: the race's worker
        // cannot find it, so a raced search would be the two-thread one again.
        race_(group != std::string("termination")) {}

  /// Runs the searches; returns the disagreements, one a line, and counts the pairs
  /// compared and skipped. A search whose baseline (none bfs, por bfs) hit the bound is
  /// not run: its pairs would be skipped.
  [[nodiscard]] std::vector<std::string> run(int& compared, int& skipped) {
    for (std::size_t i = 0; i < std::size(searches); ++i) {
      const std::size_t base = searches[i].reduce ? reduced : unreduced;
      const bool bounded = i != base && ran_[base] && bounded_(outcomes_[base]);
      ran_[i] = !bounded && (race_ || !searches[i].race);
      outcomes_[i] = ran_[i] ? search(searches[i]) : Outcome{};
    }
    std::vector<std::string> problems;
    for (std::size_t i = 0; i < std::size(searches); ++i) {
      if (!ran_[i]) continue;
      const Outcome& o = outcomes_[i];
      const std::string name = searches[i].name;
      if (failed_inside(o)) {
        problems.push_back(name + ": " + describe(o));
        continue;
      }
      if (searches[i].reduce && !o.result.stats.reduced)
        problems.push_back(name + ": the reduction did not run");
      if (o.result.verdict == Verdict::Violated) {
        if (const auto why = counterexample_error(model_, o.result); !why.empty())
          problems.push_back(name + ": counterexample " + why);
      }
    }
    if (!problems.empty()) return problems;
    for (const Pair& p : pairs) {
      if (!race_ && (searches[p.a].race || searches[p.b].race)) continue;  // Not a case.
      if (!ran_[p.a] || !ran_[p.b] || bounded_(outcomes_[p.a]) || bounded_(outcomes_[p.b])) {
        ++skipped;
        continue;
      }
      ++compared;
      compare(p, problems);
    }
    const auto &full = outcomes_[unreduced].result, &por = outcomes_[reduced].result;
    if (ran_[reduced] && complete(full) && complete(por) && por.stats.states > full.stats.states)
      problems.push_back("por bfs: more states than none bfs");
    return problems;
  }

  /// Raced searches that reported their worker's counterexample.
  [[nodiscard]] int worker_reported() const {
    int n = 0;
    for (std::size_t i = 0; i < std::size(searches); ++i)
      if (ran_[i] && outcomes_[i].result.race &&
          outcomes_[i].result.race->found_by == checker::Finder::Dfs)
        ++n;
    return n;
  }

  [[nodiscard]] std::string report() const {
    std::string out;
    for (std::size_t i = 0; i < std::size(searches); ++i) {
      out += std::string("  ") + searches[i].name + ": " +
             (ran_[i] ? describe(outcomes_[i])
                      : "not run (its baseline was bounded, or a race for termination)") +
             "\n";
    }
    return out;
  }

 private:
  [[nodiscard]] static bool bounded_(const Outcome& o) {
    return o.exception.empty() && o.result.verdict == Verdict::Incomplete;
  }

  [[nodiscard]] Outcome search(const Search& s) const {
    checker::CheckOptions options = config_.search;
    options.reduce = s.reduce ? checker::Reduction::Por : checker::Reduction::None;
    options.order = s.order;
    options.threads = s.threads;
    if (s.race) {
      options.race_seconds = 20;
      options.race_worker_first = true;
      options.bitstate_log2_bits = 22;  // 512 KiB: ample for the budget's states.
    }
    Outcome o;
    try {
      o.result = checker::explore(model_, config_.properties(), options);
    } catch (const std::exception& e) {
      o.exception = e.what();
    } catch (...) {
      o.exception = "an exception of unknown type";
    }
    return o;
  }

  /// Two searches that ended with a verdict: the same verdict, and what `p` says must agree
  /// too. A different violated property is allowed: several may fail, which one is met
  /// first depends on the order, and every counterexample was confirmed.
  void compare(const Pair& p, std::vector<std::string>& problems) const {
    const auto &x = outcomes_[p.a].result, &y = outcomes_[p.b].result;
    const std::string pair = std::string(searches[p.a].name) + " vs " + searches[p.b].name;
    if (x.verdict != y.verdict) {
      problems.push_back(pair + ": verdict " + checker::verdict_name(x.verdict) + " vs " +
                         checker::verdict_name(y.verdict));
      return;
    }
    if (p.same_graph && complete(x) && complete(y) &&
        (x.stats.states != y.stats.states || x.stats.transitions != y.stats.transitions ||
         (p.same_levels && x.stats.depth != y.stats.depth)))
      problems.push_back(pair + ": counts differ on a complete search");
    // A violation met during the search (not termination's, of the whole graph, whose
    // reported state depends on the ids within a level).
    if (!p.same_levels || x.verdict != Verdict::Violated || complete(x) || complete(y)) return;
    if (x.path.size() != y.path.size())
      problems.push_back(pair + ": counterexamples of different lengths");
  }

  config::RunConfig config_;
  model::ObjectSortingModel model_;
  std::array<Outcome, std::size(searches)> outcomes_{};
  std::array<bool, std::size(searches)> ran_{};
  bool race_;  ///< The raced searches run.
};

const char* const groups[] = {"safety,stuck", "deadlock", "termination"};

/// Writes a failing scenario to failures/ in this test's build folder; returns its path.
std::string write_failure(const std::string& toml, const std::string& name) {
  const std::filesystem::path dir = SORTCHECK_DIFF_OUT_DIR;
  std::filesystem::create_directories(dir);
  const auto path = dir / (name + ".toml");
  std::ofstream(path) << toml;
  return path.string();
}

/// What the comparisons of one scenario under one strategy found.
struct Tally {
  int pairs_compared = 0, pairs_skipped = 0;
  int scenarios_compared = 0, scenarios_partly = 0, scenarios_skipped = 0, scenarios_failed = 0;
  int race_worker_reported = 0;  ///< Raced searches that reported the worker's counterexample.
};

/// A strategy set under one reading: the defaults, or a reading the reduction must keep
/// sound too.
struct Subject {
  std::string name;  ///< The test's parameter name.
  std::string strategy;
  std::vector<std::string> variants;
  std::uint64_t count_divisor = 1;  ///< Fewer scenarios: a reading's runs cost CI time.
};

/// Compares every group on `scenario` (its file text `toml`) under `subject`; a
/// disagreement fails the test with the scenario printed and written out.
void compare_scenario(const model::Scenario& scenario, const std::string& toml,
                      const Subject& subject, Tally& tally) {
  const std::string& strategy = subject.strategy;
  std::string variant_args;
  for (const auto& v : subject.variants) variant_args += " --variant " + v;
  int compared = 0, skipped = 0;
  bool failed = false;
  for (const char* group : groups) {
    // Every pair of the first group bounded: the others search the same graph (reduced by
    // other reads, stopped by other properties) and would hit the bound too; not run.
    if (compared == 0 && skipped > 0) {
      skipped += static_cast<int>(std::size(pairs));
      continue;
    }
    std::vector<std::string> problems;
    std::optional<Case> c;
    try {
      c.emplace(scenario, strategy, subject.variants, group);
      problems = c->run(compared, skipped);
    } catch (const std::exception& e) {
      problems.push_back(std::string("exception outside the searches: ") + e.what());
    }
    const std::string report = c ? c->report() : "";
    if (c) tally.race_worker_reported += c->worker_reported();
    if (std::getenv("SORTCHECK_DIFF_VERBOSE") != nullptr)
      std::printf("%s %s %s:\n%s", scenario.name.c_str(), subject.name.c_str(), group,
                  report.c_str());
    if (problems.empty()) continue;
    failed = true;
    const std::string file = write_failure(toml, scenario.name + "-" + subject.name);
    std::string what;
    for (const auto& p : problems) what += "  " + p + "\n";
    ADD_FAILURE() << "differential: " << scenario.name << ", --strategy " << strategy
                  << variant_args << " --semantics async --property " << group << ":\n"
                  << what << "searches:\n"
                  << report << "scenario (written to " << file << "):\n"
                  << toml << "rerun: SORTCHECK_DIFF_FILE=" << file
                  << " differential_tests --gtest_filter='*/" << subject.name
                  << "', or: sortcheck check " << file << " --semantics async --strategy "
                  << strategy << variant_args << " --property " << group << " --reduce none|por";
  }
  tally.pairs_compared += compared;
  tally.pairs_skipped += skipped;
  ++(failed          ? tally.scenarios_failed
     : skipped == 0  ? tally.scenarios_compared
     : compared == 0 ? tally.scenarios_skipped
                     : tally.scenarios_partly);
}

class Differential : public ::testing::TestWithParam<Subject> {};

TEST_P(Differential, SearchesAgreeOnSmallRandomScenarios) {
  const Subject& subject = GetParam();
  const char* name = subject.name.c_str();
  Tally tally;
  if (const char* file = std::getenv("SORTCHECK_DIFF_FILE"); file != nullptr && *file != '\0') {
    std::printf("differential %s: the scenario %s\n", name, file);
    const auto scenario = config::load_scenario(file);
    std::ifstream in(file);
    compare_scenario(scenario, std::string(std::istreambuf_iterator<char>(in), {}), subject, tally);
  } else {
    const std::uint64_t seed = env_number("SORTCHECK_DIFF_SEED", default_seed);
    const std::uint64_t count =
        env_number("SORTCHECK_DIFF_COUNT", default_count / subject.count_divisor);
    std::printf(
        "differential %s: SORTCHECK_DIFF_SEED=%llu SORTCHECK_DIFF_COUNT=%llu, "
        "at most %llu states a search\n",
        name, static_cast<unsigned long long>(seed), static_cast<unsigned long long>(count),
        static_cast<unsigned long long>(budget));
    std::fflush(stdout);
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto generated = small_scenario(seed, i);
      const std::string toml = scenario_file(generated, seed, i);
      // The file's scenario, so that the one written out is the one compared.
      compare_scenario(config::parse_scenario(toml, generated.name), toml, subject, tally);
    }
  }
  std::printf(
      "differential %s: scenarios: %d compared, %d partly (some pair bounded), "
      "%d skipped (every pair bounded), %d failed; pairs of searches: %d compared, "
      "%d skipped; raced searches that reported the worker's counterexample: %d\n",
      name, tally.scenarios_compared, tally.scenarios_partly, tally.scenarios_skipped,
      tally.scenarios_failed, tally.pairs_compared, tally.pairs_skipped,
      tally.race_worker_reported);
}

/// Every strategy set under the defaults, and detection under the readings partial-order
/// reduction also covers (docs/reduction.md "Detection's clock", the ideal detector).
std::vector<Subject> subjects() {
  std::vector<Subject> out;
  for (const auto& t : model::AllStrategySets::tables) out.push_back({std::string(t.name), std::string(t.name), {}, 1});
  out.push_back({"detection_ideal", "detection", {"detection=ideal"}, 12});
  out.push_back({"detection_any_step", "detection", {"timer=any-step"}, 12});
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllStrategySets, Differential, ::testing::ValuesIn(subjects()),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(SmallScenarios, AreValidAndReproducible) {
  for (std::uint64_t i = 0; i < 200; ++i) {
    const auto s = small_scenario(7, i);
    EXPECT_NO_THROW((void)model::World(s)) << i;
    const std::string toml = scenario_file(s, 7, i);
    EXPECT_EQ(scenario_file(config::parse_scenario(toml, "t"), 7, i), toml) << i;
    EXPECT_EQ(scenario_file(small_scenario(7, i), 7, i), toml) << i;
    EXPECT_LE(s.width * s.height, 12);
  }
}

}  // namespace
}  // namespace sortcheck::differential
