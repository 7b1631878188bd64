#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include "hpn/models/optimal_transport.h"
#include "hpn/rng.h"

namespace hpn::models {
namespace {

Eigen::MatrixXd Normal(int d, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  return Eigen::MatrixXd::NullaryExpr(d, n, [&] { return StandardNormal(rng); });
}

// With n = m the optimal plan is a permutation (Birkhoff): enumerate them all.
TEST(ExactOtPlan, MatchesBruteForceOverPermutations) {
  const Eigen::MatrixXd x0 = Normal(2, 6, 1), x1 = Normal(2, 6, 2);
  std::vector<int> perm(6);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double c = 0;
    for (int i = 0; i < 6; ++i) c += (x0.col(i) - x1.col(perm[i])).squaredNorm() / 6;
    best = std::min(best, c);
  } while (std::next_permutation(perm.begin(), perm.end()));
  const OtPlan plan = ExactOtPlan(x0, x1);
  EXPECT_NEAR(plan.cost, best, 1e-8 * best);
  EXPECT_NEAR(plan.plan.sum(), 1.0, 1e-12);
}

TEST(ExactOtPlan, KeepsMarginalsForUnequalSizes) {
  const OtPlan plan = ExactOtPlan(Normal(3, 7, 3), Normal(3, 4, 4));
  EXPECT_LT((plan.plan.rowwise().sum().array() - 1.0 / 7).abs().maxCoeff(), 1e-12);
  EXPECT_LT((plan.plan.colwise().sum().array() - 1.0 / 4).abs().maxCoeff(), 1e-12);
  EXPECT_GE(plan.plan.minCoeff(), 0.0);
}

// In one dimension the optimal coupling is monotone: sorted to sorted.
TEST(ExactOtPlan, IsMonotoneInOneDimension) {
  const Eigen::MatrixXd x0 = Normal(1, 20, 5), x1 = Normal(1, 20, 6);
  std::vector<double> a(x0.data(), x0.data() + 20), b(x1.data(), x1.data() + 20);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double sorted = 0;
  for (int i = 0; i < 20; ++i) sorted += (a[i] - b[i]) * (a[i] - b[i]) / 20;
  EXPECT_NEAR(ExactOtPlan(x0, x1).cost, sorted, 1e-8 * sorted);
  EXPECT_NEAR(Wasserstein2(x0, x1), std::sqrt(sorted), 1e-8);
}

TEST(ExactOtPlan, SamePointsCostNothing) {
  const Eigen::MatrixXd x = Normal(2, 9, 7);
  Eigen::MatrixXd shuffled(2, 9);
  for (int i = 0; i < 9; ++i) shuffled.col(i) = x.col((i * 4) % 9);
  EXPECT_NEAR(ExactOtPlan(x, shuffled).cost, 0.0, 1e-12);
}

TEST(SamplePairs, FollowsThePlan) {
  const OtPlan plan = ExactOtPlan(Normal(2, 4, 8), Normal(2, 4, 9));
  std::mt19937_64 rng(0);
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(4, 4);
  for (const auto& [i, j] : SamplePairs(plan, 40000, rng)) counts(i, j) += 1.0 / 40000;
  EXPECT_LT((counts - plan.plan).cwiseAbs().maxCoeff(), 0.01);
}

TEST(ExactOtPlan, RefusesBadInput) {
  EXPECT_THROW(ExactOtPlan(Eigen::MatrixXd(2, 0), Normal(2, 3, 1)), std::invalid_argument);
  EXPECT_THROW(ExactOtPlan(Normal(2, 3, 1), Normal(3, 3, 1)), std::invalid_argument);
  Eigen::MatrixXd bad = Normal(2, 3, 1);
  bad(1, 2) = std::nan("");
  EXPECT_THROW(ExactOtPlan(bad, Normal(2, 3, 2)), std::domain_error);
}

}  // namespace
}  // namespace hpn::models
