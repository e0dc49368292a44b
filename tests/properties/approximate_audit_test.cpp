/// The approximate stores audited against the exact search (docs/approximate.md "Audit"):
/// on every example under every strategy set, where the exact search finishes, hash
/// compaction and bitstate visit the same states when it holds (and say `incomplete`, never
/// `holds`), and find a violation that replays when it does not. And a broken set planted
/// on a scenario beyond exact async search is caught within 2000 MB.

#include <gtest/gtest.h>

#include <string>

#include "checker/path.hpp"
#include "tests/properties/broken_sets.hpp"
#include "tests/properties/example_fixture.hpp"

namespace sortcheck::testing {
namespace {

using checker::StoreKind;
using checker::Verdict;

/// `r`'s counterexample replays on `m` and its last state violates the property it names.
void expect_real_counterexample(const ObjectSortingModel& m, const checker::CheckResult& r,
                                const std::string& where) {
  ASSERT_EQ(r.verdict, Verdict::Violated) << where;
  const auto path = checker::replay_indices(m, r.path);
  ASSERT_TRUE(path.has_value()) << where;
  const auto* p = properties::find(r.property);
  ASSERT_NE(p, nullptr) << where << ": " << r.property;
  EXPECT_FALSE(p->holds(m, path->states.back())) << where << ": " << r.property;
  if (p->expectation == checker::Expectation::AtTerminal) {
    EXPECT_TRUE(checker::only_self_loops(m, path->states.back())) << where;
  }
}

struct Case {
  std::string example;
  Semantics semantics;
};

TEST(ApproximateAudit, AgreesWithTheExactSearchOnEveryExampleAndSet) {
  const std::vector<Case> cases = {
      {"paper-section4", Semantics::Sync}, {"infeasible-4-4", Semantics::Sync},
      {"feasible-3-2", Semantics::Sync},   {"feasible-3-4", Semantics::Sync},
      {"paper-story", Semantics::Sync},    {"single-large", Semantics::Sync},
      {"small-objects", Semantics::Sync},  {"single-large", Semantics::Async},
      {"small-objects", Semantics::Async}};
  int compared = 0;
  for (const auto& c : cases)
    for (const auto& table : model::AllStrategySets::tables) {
      const auto m = example_model(c.example, c.semantics, table);
      for (const bool reduce : {false, true}) {
        if (reduce && c.semantics == Semantics::Sync) continue;
        const auto exact =
            check(m, "safety,stuck",
                  {.reduce = reduce ? checker::Reduction::Por : checker::Reduction::None});
        if (exact.verdict == Verdict::Incomplete) continue;
        for (const auto store : {StoreKind::HashCompaction, StoreKind::Bitstate}) {
          const std::string where = c.example + "/" + std::string(table.name) +
                                    (c.semantics == Semantics::Async ? "/async" : "/sync") +
                                    (reduce ? "/por/" : "/") + checker::store_name(store);
          const auto r =
              check(m, "safety,stuck",
                    {.reduce = reduce ? checker::Reduction::Por : checker::Reduction::None,
                     .store = store});
          ASSERT_TRUE(r.approximation.has_value()) << where;
          if (exact.verdict == Verdict::Holds) {
            EXPECT_EQ(r.verdict, Verdict::Incomplete) << where;
            EXPECT_EQ(r.stop, checker::Stop::Approximate) << where;
            if (!reduce) {
              EXPECT_EQ(r.stats.states, exact.stats.states) << where;
            }
          } else {
            expect_real_counterexample(m, r, where);
          }
          ++compared;
        }
      }
    }
  EXPECT_GE(compared, 60);
}

TEST(ApproximateAudit, CatchesAPlantedBrokenSetBeyondExactAsyncSearchWithin2000MB) {
  // The exact async search of this scenario passes 8 GB (docs/approximate.md); the broken
  // set lets a group outgrow its object's need.
  const auto broken = model::table_of<TakesEveryOffer>();
  for (const auto store : {StoreKind::HashCompaction, StoreKind::Bitstate}) {
    const config::RunConfig c = config::configure(
        config::load_scenario(std::string(SORTCHECK_TESTS_DATA_DIR) + "/five-agents-async.toml"),
        broken,
        {.semantics = "async",
         .time_limit = 300,
         .memory_limit_mb = 2000,
         .store = store == StoreKind::Bitstate ? "bitstate" : "hash-compaction",
         .bits = store == StoreKind::Bitstate ? 28u : 0u});
    const auto m = c.build();
    auto options = c.search;
    options.reduce = checker::Reduction::Por;
    const auto r = checker::explore(m, c.properties(), options);
    const std::string where = checker::store_name(store);
    expect_real_counterexample(m, r, where);
    EXPECT_EQ(properties::group_of(r.property), "safety") << where << ": " << r.property;
    ASSERT_TRUE(r.approximation.has_value());
    EXPECT_LT(r.stats.peak_memory_mb, 2000) << where;
  }
}

}  // namespace
}  // namespace sortcheck::testing
