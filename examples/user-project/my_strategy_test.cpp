// A changed strategy set, tested without touching sortcheck: `priority` (Lin & Hsu §4.2)
// with select-partner by distance alone, as `base` chooses partners.
#include <sortcheck/model/strategies/priority.hpp>
#include <sortcheck/testing.hpp>

namespace {

struct PriorityNearestPartners : sortcheck::model::Priority {
  static constexpr std::string_view name = "priority-nearest-partners";
  static constexpr std::string_view summary = "priority's select-help, base's select-partner";
  static sortcheck::model::PartnerChoice select_partners(
      const sortcheck::model::LocalView&, std::span<const sortcheck::model::Offer> offers,
      int slots) {
    return {sortcheck::model::nearest_sets(offers, slots), "nearest"};
  }
};
static_assert(sortcheck::model::StrategySet<PriorityNearestPartners>);

sortcheck::Check on(const std::string& scenario, sortcheck::model::StrategyTable strategy) {
  return {.scenario = sortcheck::load_scenario(std::string(SCENARIOS) + "/" + scenario),
          .strategy = strategy};
}

TEST(MyStrategy, AvoidsTheSectionFourDeadlock) {
  SORTCHECK_EXPECT_HOLDS(
      on("paper-section4.toml", sortcheck::model::table_of<PriorityNearestPartners>()));
}

TEST(MyStrategy, TurnsAwayTheHelpersItDoesNotNeed) {
  SORTCHECK_EXPECT_HOLDS(on("crowded.toml", sortcheck::model::table_of<PriorityNearestPartners>()));
}

TEST(MyStrategy, BaseStillDeadlocksThere) {
  EXPECT_TRUE(sortcheck::testing::violates(
      on("paper-section4.toml", sortcheck::model::table_of<sortcheck::model::Base>()), "stuck"));
}

}  // namespace
