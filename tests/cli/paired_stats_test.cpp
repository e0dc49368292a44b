/// The statistics of simulate's comparisons, against values worked by hand.

#include "cli/paired_stats.hpp"

#include <gtest/gtest.h>

namespace sortcheck::cli {
namespace {

TEST(PairedStats, WilsonIntervalsOfKnownProportions) {
  // 5 of 10: (0.2366, 0.7634); none of 200: the upper end is z^2 / (n + z^2).
  const Interval half = wilson_interval(5, 10);
  EXPECT_NEAR(half.low, 0.2366, 1e-4);
  EXPECT_NEAR(half.high, 0.7634, 1e-4);
  const Interval none = wilson_interval(0, 200);
  EXPECT_DOUBLE_EQ(none.low, 0);
  EXPECT_NEAR(none.high, 3.8415 / (200 + 3.8415), 1e-4);
  const Interval empty = wilson_interval(0, 0);
  EXPECT_EQ(empty.low, 0);
  EXPECT_EQ(empty.high, 1);
}

TEST(PairedStats, PairedDifferencesInPercentWithStudentsInterval) {
  PairedDifferences d;
  d.add(100, 110);  // +10%
  d.add(100, 90);   // -10%
  d.add(200, 200);  // equal
  EXPECT_EQ(d.cases(), 3u);
  EXPECT_EQ(d.equal(), 1u);
  EXPECT_EQ(d.b_less(), 1u);
  EXPECT_EQ(d.b_more(), 1u);
  EXPECT_NEAR(d.mean_percent(), 0, 1e-12);
  EXPECT_NEAR(d.sd_percent(), 10, 1e-12);
  // t(2) at 0.975 is 4.3027: half-width 4.3027 * 10 / sqrt(3).
  EXPECT_NEAR(d.mean_interval().high, 4.3027 * 10 / 1.7320508, 1e-3);
  EXPECT_NEAR(d.mean_interval().low, -4.3027 * 10 / 1.7320508, 1e-3);
  // ((1.95996 + 0.84162) * 10 / 3)^2 = 87.2: 88 cases.
  EXPECT_EQ(d.cases_to_resolve(3), 88u);
}

TEST(PairedStats, IdenticalRunsGiveAZeroWidthInterval) {
  PairedDifferences d;
  for (int i = 1; i <= 50; ++i) d.add(i * 10, i * 10);
  EXPECT_EQ(d.equal(), 50u);
  EXPECT_EQ(d.mean_interval().low, 0);
  EXPECT_EQ(d.mean_interval().high, 0);
}

}  // namespace
}  // namespace sortcheck::cli
