// The skeleton of a strategy set written from scratch (docs/api.md "A strategy set of your
// own" shows this file): Lin & Hsu §3's three strategies, each a static function.
#include <sortcheck/api.hpp>
#include <sortcheck/checker/explorer.hpp>
#include <sortcheck/config/run_config.hpp>
#include <sortcheck/config/scenario_file.hpp>
#include <sortcheck/model/strategies/strategy_set.hpp>
#include <sortcheck/testing.hpp>

namespace {

namespace model = sortcheck::model;

struct FarthestFirst {
  static constexpr std::string_view name = "farthest-first";
  static constexpr std::string_view summary = "helps the farthest requester; nearest partners";
  static constexpr model::DeadlockHandling handling = model::DeadlockHandling::None;

  // Strategy 1, when-help: which states answer a queued help.
  static bool when_help(const model::LocalView& me) {
    return me.phase == model::Phase::Searching || me.phase == model::Phase::Idle;
  }
  // Strategy 2, select-help: the indices of the requests it may answer (ties: every one is
  // explored), and the rule's name for the trace.
  static model::HelpChoice select_help(const model::LocalView&,
                                       std::span<const model::HelpRequest> requests) {
    return {model::argmin_all(requests, [](const model::HelpRequest& r) { return -r.distance; }),
            "farthest"};
  }
  // Strategies 3-4, select-partner: the sets of offers it may accept, `slots` at most.
  static model::PartnerChoice select_partners(const model::LocalView&,
                                              std::span<const model::Offer> offers, int slots) {
    return {model::nearest_sets(offers, slots), "nearest"};
  }
};
static_assert(model::StrategySet<FarthestFirst>);

const std::string section4 = std::string(SCENARIOS) + "/paper-section4.toml";

TEST(Skeleton, ChecksThroughTheApi) {
  const sortcheck::Check c{.scenario = sortcheck::load_scenario(section4),
                           .strategy = model::table_of<FarthestFirst>(),
                           .properties = "safety,stuck"};
  EXPECT_NE(sortcheck::check(c).verdict, sortcheck::checker::Verdict::Incomplete);
}

TEST(Skeleton, ChecksThroughOneRunsConfiguration) {
  namespace sc = sortcheck::config;
  const sc::RunConfig run = sc::configure(sc::load_scenario(section4), model::table_of<FarthestFirst>(),
                                          {.semantics = "async", .properties = "safety,stuck"});
  const auto m = run.build();
  const auto r = sortcheck::checker::explore(m, run.properties(), run.search);
  EXPECT_NE(r.verdict, sortcheck::checker::Verdict::Incomplete);
}

}  // namespace
