#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "hpn/rng.h"

namespace hpn {
namespace {

TEST(Rng, SameSeedSameDraws) {
  std::mt19937_64 a(11), b(11);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(StandardNormal(a), StandardNormal(b));
    EXPECT_EQ(Uniform01(a), Uniform01(b));
  }
}

TEST(Rng, StandardNormalMoments) {
  std::mt19937_64 rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double x = StandardNormal(rng);
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.01);
}

TEST(Rng, Uniform01StaysInUnitInterval) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 100000; ++i) {
    const double u = Uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Rng, UniformIndexCoversRangeEvenly) {
  std::mt19937_64 rng(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) counts[UniformIndex(rng, 7)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  EXPECT_THROW(UniformIndex(rng, 0), std::invalid_argument);
}

TEST(Rng, ShuffleIsAPermutationAndSeeded) {
  std::vector<int> a(50), b(50);
  std::iota(a.begin(), a.end(), 0);
  b = a;
  std::mt19937_64 r1(4), r2(4);
  Shuffle(a, r1);
  Shuffle(b, r2);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(50);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(sorted, expected);
  EXPECT_NE(a, expected);
}

TEST(Rng, DerivedSeedsDifferPerStream) {
  EXPECT_NE(DeriveSeed(0, 0), DeriveSeed(0, 1));
  EXPECT_NE(DeriveSeed(0, 1), DeriveSeed(1, 0));
  EXPECT_EQ(DeriveSeed(5, 9), DeriveSeed(5, 9));
}

}  // namespace
}  // namespace hpn
