#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "hpn/inference/operator_assignment.h"
#include "hpn/rng.h"

namespace hpn::inference {
namespace {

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
  ASSERT_TRUE(a.summary.converged()) << a.summary.message;
  EXPECT_EQ(a.accuracy, 1.0);
  // A strong signal (8 sigma) leaves each episode's weight on one operator.
  EXPECT_GT(a.weights.rowwise().maxCoeff().minCoeff(), 0.9);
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
  ASSERT_TRUE(counted.summary.converged()) << counted.summary.message;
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
