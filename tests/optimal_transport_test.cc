#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include "hpn/models/flows/optimal_transport.h"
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
  EXPECT_NEAR(plan.Dense().sum(), 1.0, 1e-12);
}

TEST(ExactOtPlan, KeepsMarginalsForUnequalSizes) {
  const OtPlan plan = ExactOtPlan(Normal(3, 7, 3), Normal(3, 4, 4));
  EXPECT_LT((plan.Dense().rowwise().sum().array() - 1.0 / 7).abs().maxCoeff(), 1e-12);
  EXPECT_LT((plan.Dense().colwise().sum().array() - 1.0 / 4).abs().maxCoeff(), 1e-12);
  EXPECT_GE(plan.Dense().minCoeff(), 0.0);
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
  EXPECT_LT((counts - plan.Dense()).cwiseAbs().maxCoeff(), 0.01);
}

// The assignment solver (n = m) and the network simplex solve the same problem.
TEST(ExactOtPlan, AssignmentAndNetworkSimplexAgree) {
  for (uint64_t seed : {11, 12, 13}) {
    const Eigen::MatrixXd x0 = Normal(3, 60, seed), x1 = Normal(3, 60, seed + 100);
    const OtPlan a = ExactOtPlan(x0, x1, OtSolver::kAssignment);
    const OtPlan b = ExactOtPlan(x0, x1, OtSolver::kNetworkSimplex);
    EXPECT_NEAR(a.cost, b.cost, 1e-7 * b.cost) << "seed " << seed;
    // A permutation: one entry of 1/n per row and column.
    EXPECT_EQ(a.couplings.size(), 60u);
    EXPECT_EQ((a.Dense().array() > 0.0).count(), 60);
  }
  EXPECT_THROW(ExactOtPlan(Normal(2, 4, 1), Normal(2, 5, 2), OtSolver::kAssignment), std::invalid_argument);
}

TEST(SinkhornPlan, KeepsMarginalsAndApproachesTheExactCost) {
  const Eigen::MatrixXd x0 = Normal(2, 40, 21), x1 = Normal(2, 30, 22);
  const double exact = ExactOtPlan(x0, x1).cost;
  SinkhornOptions options;
  options.epsilon = 0.02;
  options.max_iterations = 20000;
  const OtPlan plan = SinkhornPlan(x0, x1, options);
  EXPECT_LT((plan.Dense().rowwise().sum().array() * 40 - 1.0).abs().maxCoeff(), 1e-6);
  EXPECT_LT((plan.Dense().colwise().sum().array() * 30 - 1.0).abs().maxCoeff(), 1e-6);
  EXPECT_GE(plan.cost, exact - 1e-9);
  EXPECT_LT(plan.cost, exact * 1.1);
  // A larger epsilon blurs the plan: a higher transport cost.
  options.epsilon = 1.0;
  EXPECT_GT(SinkhornPlan(x0, x1, options).cost, plan.cost);
}

TEST(SinkhornPlan, UnconvergedIsAnError) {
  SinkhornOptions options;
  options.epsilon = 0.02;
  options.max_iterations = 1;
  EXPECT_THROW(SinkhornPlan(Normal(2, 50, 1), Normal(2, 37, 2), options), std::runtime_error);
  options.epsilon = 1e-4;  // the kernel would underflow
  EXPECT_THROW(SinkhornPlan(Normal(2, 50, 1), Normal(2, 37, 2), options), std::invalid_argument);
  options.epsilon = 0.0;
  EXPECT_THROW(SinkhornPlan(Normal(2, 5, 1), Normal(2, 5, 2), options), std::domain_error);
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
