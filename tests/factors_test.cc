#include <gtest/gtest.h>

#include "cost_check.h"
#include "hpn/inference/factors.h"
#include "hpn/models/model_training.h"
#include "small_models.h"
#include "test_models.h"

namespace hpn::inference {
namespace {

std::vector<double> Column(const Eigen::MatrixXd& m, int c) {
  return std::vector<double>(m.col(c).data(), m.col(c).data() + m.rows());
}

TEST(PhysicsFactor, LogLikelihoodMatchesTheModelsBatchLikelihood) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = hpn::testing::SmallArm7Dataset(5).Flatten();
  const Eigen::VectorXd batch = m.f.LogLikelihood(t.states, t.actions, t.next_states);
  for (int i = 0; i < 10; ++i) {
    const PhysicsFactor factor(m.f, t.next_states.col(i));
    EXPECT_NEAR(LogLikelihood(factor, t.states.col(i).data(), t.actions.col(i).data()), batch[i],
                1e-9 * std::abs(batch[i]));
  }
}

TEST(PhysicsFactor, ClosedFormForLinearGaussian) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2), b = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::Vector2d c(0.5, -0.5), sigma(0.1, 0.2);
  const models::DynamicsModel f = hpn::testing::LinearDynamics(a, b, c, sigma);
  const Eigen::Vector2d z(1.0, 2.0), u(0.3, -0.1), next(1.9, 1.0);
  const PhysicsFactor factor(f, next);
  const Eigen::Vector2d r = (z + u + c - next).cwiseQuotient(sigma);
  const double expected = -0.5 * r.squaredNorm() - std::log(2 * M_PI) - std::log(0.1) - std::log(0.2);
  EXPECT_NEAR(LogLikelihood(factor, z.data(), u.data()), expected, 1e-12);
}

// The analytic cost (f's folded network, forward-mode Jacobian) and the autodiff one.
TEST(PhysicsFactor, AnalyticAndAutodiffJacobiansMatchNumericDiff) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  const PhysicsFactor factor(m.f, t.next_states.col(3));
  const std::vector<std::vector<double>> at = {Column(t.states, 3), Column(t.actions, 3)};
  hpn::testing::ExpectJacobiansMatchCentralDifferences(*MakeCostFunction(factor), at);
  hpn::testing::ExpectJacobiansMatchCentralDifferences(*MakeCostFunction<PhysicsFactor>(factor), at);
}

TEST(HabitFactor, LogLikelihoodMatchesTheModelsBatchLikelihood) {
  const hpn::testing::SmallModels m;
  const TransitionTable data = hpn::testing::SmallArm7Dataset(5).Flatten();
  for (int k = -1; k < m.g.num_operators(); ++k) {
    const models::HabitModel& g = k < 0 ? m.pooled : m.g;  // k = -1: the pooled prior
    const Eigen::VectorXd batch = g.LogLikelihood(k, data.states, data.commands, data.actions);
    const HabitFactor factor(g, k, data.commands.col(2));
    EXPECT_NEAR(LogLikelihood(factor, data.states.col(2).data(), data.actions.col(2).data()), batch[2],
                1e-9 * std::abs(batch[2]));
  }
}

TEST(HabitFactor, JacobianMatchesNumericDiff) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  for (int k : {0, 2}) {
    const HabitFactor factor(m.g, k, t.commands.col(5));
    hpn::testing::ExpectJacobiansMatchCentralDifferences(*MakeCostFunction(factor),
                                                         {Column(t.states, 5), Column(t.actions, 5)});
  }
}

TEST(StatePriorFactor, ClosedFormAndJacobian) {
  const Eigen::Vector3d reference(0.1, -0.2, 0.3), z(0.2, 0.0, 0.25);
  const StatePriorFactor prior(reference, 0.5);
  const double expected = -0.5 * ((z - reference) / 0.5).squaredNorm() - 1.5 * std::log(2 * M_PI) - 3 * std::log(0.5);
  EXPECT_NEAR(LogLikelihood(prior, z.data(), nullptr), expected, 1e-12);
  hpn::testing::ExpectJacobiansMatchCentralDifferences(*MakeCostFunction(prior), {{0.2, 0.0, 0.25}});
}

// The batched modes are the same residuals and noise models as the one-target factors.
TEST(BatchedFactors, EqualTheOneTargetFactors) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  const int n = 40;
  BatchedPhysicsFactor<double> physics(m.f);
  BatchedPhysicsFactor<float> physics32(m.f);
  Eigen::VectorXd m2(n), l(n), m2_32(n), l32(n);
  physics.Evaluate(t.states.leftCols(n), t.actions.leftCols(n), t.next_states.leftCols(n), m2, l);
  physics32.Evaluate(t.states.leftCols(n).cast<float>(), t.actions.leftCols(n).cast<float>(),
                     t.next_states.leftCols(n).cast<float>(), m2_32, l32);
  BatchedHabitFactor<double> habit(m.g, 1);
  Eigen::VectorXd lh(n);
  habit.Evaluate(t.states.leftCols(n), t.commands.leftCols(n), t.actions.leftCols(n), lh);
  for (int i = 0; i < n; ++i) {
    const PhysicsFactor one(m.f, t.next_states.col(i));
    const double expected = LogLikelihood(one, t.states.col(i).data(), t.actions.col(i).data());
    EXPECT_NEAR(l[i], expected, 1e-8 * (1 + std::abs(expected)));
    EXPECT_NEAR(l[i], one.noise().LogDensityOfMahalanobis2(m2[i]), 1e-9 * (1 + std::abs(expected)));
    EXPECT_NEAR(l32[i], expected, 2e-3 * (1 + std::abs(expected)));  // float32: rounding of a sharp Gaussian
    const HabitFactor hab(m.g, 1, t.commands.col(i));
    const double expected_habit = LogLikelihood(hab, t.states.col(i).data(), t.actions.col(i).data());
    EXPECT_NEAR(lh[i], expected_habit, 1e-8 * (1 + std::abs(expected_habit)));
  }
}

TEST(Factors, RefuseBadInput) {
  const hpn::testing::SmallModels m;
  EXPECT_THROW(PhysicsFactor(m.f, Eigen::VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(PhysicsFactor(m.f, Eigen::VectorXd::Zero(7), densities::DiagonalGaussian(Eigen::VectorXd::Ones(6))),
               std::invalid_argument);
  Eigen::VectorXd next = Eigen::VectorXd::Zero(7);
  next[0] = std::nan("");
  EXPECT_THROW(PhysicsFactor(m.f, next), std::domain_error);
  EXPECT_THROW(HabitFactor(m.g, 5, Eigen::VectorXd::Zero(4)), std::invalid_argument);   // unknown operator
  EXPECT_THROW(HabitFactor(m.g, -1, Eigen::VectorXd::Zero(4)), std::invalid_argument);  // no pooled prior
  EXPECT_THROW(HabitFactor(m.g, 0, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(StatePriorFactor(Eigen::VectorXd::Zero(3), -1.0), std::domain_error);
}

}  // namespace
}  // namespace hpn::inference
