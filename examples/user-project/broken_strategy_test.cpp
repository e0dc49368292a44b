// A strategy set broken on purpose: select-partner accepts every will-help, however few
// slots are left. The test fails, and its message is the readable counterexample.
#include <sortcheck/model/strategies/base.hpp>
#include <sortcheck/testing.hpp>

namespace {

struct TakesEveryOffer : sortcheck::model::Base {
  static constexpr std::string_view name = "takes-every-offer";
  static constexpr std::string_view summary = "broken on purpose: accepts every will-help";
  static sortcheck::model::PartnerChoice select_partners(
      const sortcheck::model::LocalView&, std::span<const sortcheck::model::Offer> offers, int) {
    std::vector<std::uint16_t> all;
    for (std::size_t i = 0; i < offers.size(); ++i) all.push_back(static_cast<std::uint16_t>(i));
    return {{all}, "every offer"};
  }
};

TEST(BrokenStrategy, KeepsWithinTheGroupItNeeds) {
  SORTCHECK_EXPECT_HOLDS((sortcheck::Check{
      .scenario = sortcheck::load_scenario(std::string(SCENARIOS) + "/crowded.toml"),
      .strategy = sortcheck::model::table_of<TakesEveryOffer>(),
      .properties = "safety"}));
}

}  // namespace
