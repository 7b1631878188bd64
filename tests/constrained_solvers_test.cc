#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>

#include "hpn/inference/constrained_solvers.h"
#include "hpn/rng.h"
#include "test_models.h"

namespace hpn::inference {
namespace {

struct LinearProblem {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2), b = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd g = -0.2 * Eigen::MatrixXd::Identity(2, 2), h = Eigen::MatrixXd::Ones(2, 1);
  Eigen::Vector2d c{0.0, 0.1}, d{0.3, -0.2}, sf{0.01, 0.02}, sk{0.2, 0.3};
  models::DynamicsModel f = hpn::testing::LinearDynamics(a, b, c, sf);
  models::HabitModel habits = hpn::testing::LinearHabits({g}, {h}, {d}, {sk});
  Eigen::Vector2d next{0.8, -0.3}, reference{0.2, 0.1};
  Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.4);
};

// Closed form: minimise |J x - r|^2 / 2 s.t. |M x - y|^2 <= R. On the boundary the KKT
// conditions give (J'J + 2 mu M'M) x = J'r + 2 mu M'y, with mu found by bisection.
Eigen::VectorXd ClosedFormFeasiblePast(const LinearProblem& p, double prior_sigma, double radius2) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(4, 4), m(2, 4);
  Eigen::VectorXd r(4);
  const Eigen::Matrix2d wk = p.sk.cwiseInverse().asDiagonal(), wf = p.sf.cwiseInverse().asDiagonal();
  j.block(0, 0, 2, 2) = -wk * p.g;
  j.block(0, 2, 2, 2) = wk;
  r.head(2) = wk * (p.h * p.u + p.d);
  j.block(2, 0, 2, 2) = Eigen::Matrix2d::Identity() / prior_sigma;
  r.tail(2) = p.reference / prior_sigma;
  m << wf * p.a, wf * p.b;
  const Eigen::Vector2d y = wf * (p.next - p.c);
  auto solve = [&](double mu) {
    return Eigen::VectorXd((j.transpose() * j + 2 * mu * m.transpose() * m)
                               .ldlt()
                               .solve(j.transpose() * r + 2 * mu * m.transpose() * y));
  };
  const Eigen::VectorXd free = solve(0.0);
  if ((m * free - y).squaredNorm() <= radius2) return free;
  double lo = 0.0, hi = 1.0;
  while ((m * solve(hi) - y).squaredNorm() > radius2) hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((m * solve(mid) - y).squaredNorm() > radius2 ? lo : hi) = mid;
  }
  return solve(hi);
}

TEST(SolveFeasiblePast, SatisfiesTheConstraintAndMatchesTheClosedForm) {
  const LinearProblem p;
  FeasiblePastOptions options;
  options.prior_sigma = 0.3;
  const FeasiblePast solved = SolveFeasiblePast(p.f, p.habits, 0, p.next, p.u, p.reference,
                                                p.reference, Eigen::Vector2d::Zero(), options);
  ASSERT_TRUE(solved.summary.converged) << solved.summary.status;
  const double radius2 = boost::math::quantile(boost::math::chi_squared(2), 0.99);
  EXPECT_NEAR(solved.radius2, radius2, 1e-12);
  EXPECT_LE(solved.mahalanobis2, radius2 * (1 + 1e-6));
  const Eigen::VectorXd expected = ClosedFormFeasiblePast(p, options.prior_sigma, radius2);
  EXPECT_LT((solved.state - expected.head(2)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((solved.action - expected.tail(2)).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(SolveFeasiblePast, KeepsActionLimits) {
  const LinearProblem p;
  FeasiblePastOptions options;
  options.action_lower = Eigen::Vector2d(-0.1, -0.1);
  options.action_upper = Eigen::Vector2d(0.1, 0.1);
  const FeasiblePast solved = SolveFeasiblePast(p.f, p.habits, 0, p.next, p.u, p.reference,
                                                p.reference, Eigen::Vector2d::Zero(), options);
  EXPECT_TRUE((solved.action.array().abs() <= 0.1 + 1e-9).all()) << solved.action.transpose();
  EXPECT_LE(solved.mahalanobis2, solved.radius2 * (1 + 1e-6)) << solved.summary.status;
}

TEST(SolveFeasiblePast, ReportsInfeasibleProblems) {
  const LinearProblem p;
  FeasiblePastOptions options;  // the state pinned far from any past of next
  options.state_lower = options.state_upper = Eigen::Vector2d(5.0, 5.0);
  options.action_lower = options.action_upper = Eigen::Vector2d(0.0, 0.0);
  const FeasiblePast solved = SolveFeasiblePast(p.f, p.habits, 0, p.next, p.u, p.reference,
                                                p.reference, Eigen::Vector2d::Zero(), options);
  EXPECT_FALSE(solved.summary.converged);
  EXPECT_FALSE(solved.summary.status.empty());
}

// Synthetic likelihoods with a planted operator per episode.
Eigen::MatrixXd PlantedLikelihoods(const std::vector<int>& truth, int k, double signal, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd l(truth.size(), k);
  for (size_t i = 0; i < truth.size(); ++i) {
    for (int c = 0; c < k; ++c) l(i, c) = (c == truth[i] ? signal : 0.0) + StandardNormal(rng);
  }
  return l;
}

TEST(AssignOperators, RecoversPlantedOperators) {
  std::vector<int> truth;
  for (int i = 0; i < 40; ++i) truth.push_back(i % 4);
  const Assignment a = AssignOperators(PlantedLikelihoods(truth, 4, 8.0, 1), truth);
  ASSERT_TRUE(a.summary.converged) << a.summary.status;
  EXPECT_EQ(a.accuracy, 1.0);
  EXPECT_LT((a.weights.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-6);
  EXPECT_GE(a.weights.minCoeff(), 0.0);
}

TEST(AssignOperators, AccuracyIsTakenAfterBestLabelMatching) {
  std::vector<int> truth;
  for (int i = 0; i < 30; ++i) truth.push_back(i % 3);
  Eigen::MatrixXd l = PlantedLikelihoods(truth, 3, 8.0, 2);
  const Eigen::MatrixXd permuted = l(Eigen::all, std::vector<int>{2, 0, 1});  // labels renamed
  const Assignment a = AssignOperators(permuted, truth);
  EXPECT_EQ(a.accuracy, 1.0);
  EXPECT_NE(a.hard, truth);
  EXPECT_EQ(a.matched, truth);
}

TEST(AssignOperators, KnownCountsBalanceAnAmbiguousAssignment) {
  // Every episode prefers operator 0 slightly; the counts say each has 5 episodes.
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(15, 3);
  l.col(0).setConstant(0.1);
  for (int i = 0; i < 15; ++i) l(i, i % 3) += 2.0;
  AssignmentOptions options;
  options.tau = 0.05;
  const Assignment free = AssignOperators(l, {});
  options.known_counts = {5, 5, 5};
  const Assignment counted = AssignOperators(l, {}, options);
  ASSERT_TRUE(counted.summary.converged) << counted.summary.status;
  const Eigen::VectorXd columns = counted.weights.colwise().sum().transpose();
  EXPECT_LT((columns.array() - 5.0).abs().maxCoeff(), 1e-6);
  EXPECT_GT(free.weights.col(0).sum(), 5.0);  // without counts operator 0 takes more
}

TEST(AssignOperators, RefusesBadInput) {
  const Eigen::MatrixXd l = Eigen::MatrixXd::Zero(4, 2);
  AssignmentOptions options;
  options.tau = 0.0;
  EXPECT_THROW(AssignOperators(l, {}, options), std::domain_error);
  options.tau = 1.0;
  options.known_counts = {1, 2};
  EXPECT_THROW(AssignOperators(l, {}, options), std::invalid_argument);
  Eigen::MatrixXd bad = l;
  bad(1, 1) = std::nan("");
  EXPECT_THROW(AssignOperators(bad, {}), std::domain_error);
  EXPECT_THROW(AssignOperators(Eigen::MatrixXd(0, 2), {}), std::invalid_argument);
}

TEST(BestLabelMatching, FindsThePermutation) {
  const std::vector<int> truth = {0, 0, 1, 1, 2, 2, 2};
  const std::vector<int> labels = {1, 1, 2, 2, 0, 0, 1};
  EXPECT_EQ(BestLabelMatching(labels, truth, 3), (std::vector<int>{2, 0, 1}));
}

}  // namespace
}  // namespace hpn::inference
