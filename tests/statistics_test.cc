// The summary statistics behind the reports' std, radii and intervals.
#include "hpn/statistics.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace hpn {
namespace {

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(Median({-1.0}), -1.0);
  EXPECT_THROW(Median({}), std::invalid_argument);
}

TEST(Statistics, RowPopulationStdSurvivesALargeMean) {
  // 1e8 + {1, 2, 3} per row: the population std is sqrt(2/3), which a one-pass
  // E[x^2] - E[x]^2 loses to cancellation.
  Eigen::MatrixXd samples(2, 3);
  samples << 1e8 + 1, 1e8 + 2, 1e8 + 3, -1.0, 0.0, 1.0;
  const RowMoments m = RowMeanAndPopulationStd(samples);
  EXPECT_DOUBLE_EQ(m.mean[0], 1e8 + 2);
  EXPECT_NEAR(m.std[0], std::sqrt(2.0 / 3.0), 1e-9);
  EXPECT_NEAR(m.std[1], std::sqrt(2.0 / 3.0), 1e-15);
  EXPECT_THROW(RowMeanAndPopulationStd(Eigen::MatrixXd(2, 0)), std::invalid_argument);
}

TEST(Statistics, PercentileIntervalInterpolatesTheQuantiles) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(100 - i);  // 0..100, any order
  const Interval i = PercentileInterval(v, 0.95);
  EXPECT_NEAR(i.low, 2.5, 1e-12);
  EXPECT_NEAR(i.high, 97.5, 1e-12);
  EXPECT_THROW(PercentileInterval(v, 1.0), std::invalid_argument);
  EXPECT_THROW(PercentileInterval({}, 0.9), std::invalid_argument);
}

// Clopper-Pearson against values tabulated elsewhere (e.g. R's binom.test).
TEST(Statistics, ClopperPearsonMatchesTheExactInterval) {
  const Interval half = ClopperPearsonInterval(5, 10, 0.95);
  EXPECT_NEAR(half.low, 0.187086, 1e-6);
  EXPECT_NEAR(half.high, 0.812914, 1e-6);
  const Interval none = ClopperPearsonInterval(0, 20, 0.95);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.168433, 1e-6);
  const Interval all = ClopperPearsonInterval(20, 20, 0.95);
  EXPECT_NEAR(all.low, 0.831567, 1e-6);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  EXPECT_THROW(ClopperPearsonInterval(3, 2, 0.95), std::domain_error);
  EXPECT_THROW(ClopperPearsonInterval(0, 0, 0.95), std::domain_error);
}

TEST(Statistics, SampleStdIsStableForALargeMean) {
  const MeanAndStd m = SampleMeanAndStd({1e8 + 1, 1e8 + 2, 1e8 + 3});
  EXPECT_DOUBLE_EQ(m.std, 1.0);
  EXPECT_EQ(m.count, 3);
}

}  // namespace
}  // namespace hpn
