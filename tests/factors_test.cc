#include <gtest/gtest.h>

#include "hpn/inference/factors.h"
#include "hpn/models/model_training.h"
#include "test_models.h"
#include "test_util.h"

namespace hpn::inference {
namespace {

models::DynamicsModel SmallNonlinearDynamics() {
  models::DynamicsTraining t;
  t.train.epochs = 2;
  return models::FitDynamicsModel(hpn::testing::SmallArm7Dataset(), {models::DynamicsKind::kResidual, {8, 8}}, t)
      .model;
}

TEST(PhysicsFactor, LogLikelihoodMatchesTheModelsBatchLikelihood) {
  const models::DynamicsModel f = SmallNonlinearDynamics();
  const TransitionTable t = hpn::testing::SmallArm7Dataset(5).Flatten();
  const Eigen::VectorXd batch = f.LogLikelihood(t.states, t.actions, t.next_states);
  for (int i = 0; i < 10; ++i) {
    const PhysicsFactor<models::DynamicsModel> factor(f, t.next_states.col(i), f.noise().sigma());
    EXPECT_NEAR(LogLikelihood(factor, t.states.col(i).data(), t.actions.col(i).data()), batch[i],
                1e-9 * std::abs(batch[i]));
  }
}

TEST(PhysicsFactor, ClosedFormForLinearGaussian) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2), b = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::Vector2d c(0.5, -0.5), sigma(0.1, 0.2);
  const models::DynamicsModel f = hpn::testing::LinearDynamics(a, b, c, sigma);
  const Eigen::Vector2d z(1.0, 2.0), u(0.3, -0.1), next(1.9, 1.0);
  const PhysicsFactor<models::DynamicsModel> factor(f, next, sigma);
  const Eigen::Vector2d r = (z + u + c - next).cwiseQuotient(sigma);
  const double expected = -0.5 * r.squaredNorm() - std::log(2 * M_PI) - std::log(0.1) - std::log(0.2);
  EXPECT_NEAR(LogLikelihood(factor, z.data(), u.data()), expected, 1e-12);
}

// Through CostFunction::Evaluate with plain arrays: ceres::GradientChecker hands back
// Eigen matrices allocated inside libceres, whose alignment differs from hpn's
// (EIGEN_MAX_ALIGN_BYTES=64, src/CMakeLists.txt), so it cannot be used here.
TEST(PhysicsFactor, AutodiffJacobianMatchesNumericDiff) {
  const models::DynamicsModel f = SmallNonlinearDynamics();
  const TransitionTable t = hpn::testing::SmallArm7Dataset(5).Flatten();
  const PhysicsFactor<models::DynamicsModel> factor(f, t.next_states.col(3), f.noise().sigma());
  const auto cost = MakeCostFunction<PhysicsFactor<models::DynamicsModel>, 7, 7>(factor);
  std::vector<double> z(t.states.col(3).data(), t.states.col(3).data() + 7);
  std::vector<double> a(t.actions.col(3).data(), t.actions.col(3).data() + 7);
  double residual[7], jz[49], ja[49];
  const double* blocks[] = {z.data(), a.data()};
  double* jacobians[] = {jz, ja};
  ASSERT_TRUE(cost->Evaluate(blocks, residual, jacobians));
  for (int b = 0; b < 2; ++b) {
    std::vector<double>& x = b == 0 ? z : a;
    for (int j = 0; j < 7; ++j) {
      const double saved = x[j];
      double plus[7], minus[7];
      x[j] = saved + 1e-6;
      cost->Evaluate(blocks, plus, nullptr);
      x[j] = saved - 1e-6;
      cost->Evaluate(blocks, minus, nullptr);
      x[j] = saved;
      for (int i = 0; i < 7; ++i) {
        const double numeric = (plus[i] - minus[i]) / 2e-6;
        const double analytic = jacobians[b][i * 7 + j];  // row-major, residual x parameter
        EXPECT_NEAR(analytic, numeric, 1e-5 * (1 + std::abs(numeric))) << b << " " << i << " " << j;
      }
    }
  }
}

TEST(HabitFactor, LogLikelihoodMatchesTheModelsBatchLikelihood) {
  models::HabitTraining t;
  t.train.epochs = 2;
  const models::HabitModel g = models::FitHabitModel(hpn::testing::SmallArm7Dataset(), {{8}}, t).model;
  const TransitionTable data = hpn::testing::SmallArm7Dataset(5).Flatten();
  for (int k = 0; k < g.num_operators(); ++k) {
    const Eigen::VectorXd batch = g.LogLikelihood(k, data.states, data.commands, data.actions);
    const OperatorHabit habit(g, k);
    const HabitFactor<OperatorHabit> factor(habit, data.commands.col(2), habit.sigma());
    EXPECT_NEAR(LogLikelihood(factor, data.states.col(2).data(), data.actions.col(2).data()),
                batch[2], 1e-9 * std::abs(batch[2]));
  }
}

TEST(Factors, RefuseBadInput) {
  const models::DynamicsModel f = SmallNonlinearDynamics();
  Eigen::VectorXd sigma = f.noise().sigma();
  EXPECT_THROW(PhysicsFactor<models::DynamicsModel>(f, Eigen::VectorXd::Zero(6), sigma),
               std::invalid_argument);
  sigma[2] = -0.1;
  EXPECT_THROW(PhysicsFactor<models::DynamicsModel>(f, Eigen::VectorXd::Zero(7), sigma),
               std::domain_error);
  Eigen::VectorXd next = Eigen::VectorXd::Zero(7);
  next[0] = std::nan("");
  EXPECT_THROW(PhysicsFactor<models::DynamicsModel>(f, next, f.noise().sigma()), std::domain_error);
  std::mt19937_64 rng(0);
  const models::HabitModel g(7, 4, 7, 2, {}, rng);
  EXPECT_THROW(OperatorHabit(g, 5), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::inference
