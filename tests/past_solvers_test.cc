#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "hpn/inference/past_solvers.h"
#include "test_models.h"

namespace hpn::inference {
namespace {

struct LinearGaussianWorld {
  Eigen::MatrixXd a, b, g, h;
  Eigen::VectorXd c, d, sigma_f, sigma_k;
  models::DynamicsModel f;
  models::HabitModel habits;
};

LinearGaussianWorld MakeWorld() {
  LinearGaussianWorld w;
  w.a.resize(3, 3);
  w.a << 0.9, 0.1, 0.0, 0.0, 1.0, 0.2, -0.1, 0.0, 0.8;
  w.b.resize(3, 3);
  w.b << 0.5, 0.1, 0.0, 0.0, 0.4, 0.0, 0.1, 0.0, 0.6;
  w.c = Eigen::Vector3d(0.1, -0.2, 0.05);
  w.g = -0.3 * Eigen::MatrixXd::Identity(3, 3);
  w.h = Eigen::MatrixXd::Ones(3, 2) * 0.5;
  w.d = Eigen::Vector3d(0.0, 0.1, -0.1);
  w.sigma_f = Eigen::Vector3d(0.01, 0.02, 0.015);
  w.sigma_k = Eigen::Vector3d(0.3, 0.2, 0.25);
  w.f = hpn::testing::LinearDynamics(w.a, w.b, w.c, w.sigma_f);
  w.habits = hpn::testing::LinearHabits({w.g}, {w.h}, {w.d}, {w.sigma_k});
  return w;
}

TEST(SolveInverseDynamics, MatchesTheClosedForm) {
  const LinearGaussianWorld w = MakeWorld();
  const Eigen::Vector3d z(0.2, -0.4, 1.0), next(0.5, -0.1, 0.9);
  const SolvedPast solved = SolveInverseDynamics(w.f, z, next, Eigen::Vector3d::Zero());
  const Eigen::Vector3d expected = w.b.lu().solve(next - w.a * z - w.c);
  EXPECT_TRUE(solved.summary.converged) << solved.summary.message;
  EXPECT_LT((solved.action - expected).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(solved.state, z);
}

// The MAP past of a linear-Gaussian model is a weighted least-squares solution.
TEST(SolveMapPast, MatchesTheClosedFormForLinearGaussian) {
  const LinearGaussianWorld w = MakeWorld();
  const Eigen::Vector3d next(0.5, -0.1, 0.9), reference(0.4, 0.0, 1.0);
  const Eigen::Vector2d u(0.2, -0.3);
  PastSolverOptions options;
  options.lambda = 0.7;
  options.prior_sigma = 0.5;
  const SolvedPast solved = SolveMapPast(w.f, &w.habits, 0, next, u, reference,
                                         Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), options);
  // Unknowns x = [z; a]; rows: physics, sqrt(lambda) * habit, prior, each whitened.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(9, 6);
  Eigen::VectorXd y(9);
  const Eigen::DiagonalMatrix<double, 3> wf(w.sigma_f.cwiseInverse()), wk(w.sigma_k.cwiseInverse());
  m.block(0, 0, 3, 3) = wf * w.a;
  m.block(0, 3, 3, 3) = wf * w.b;
  y.head(3) = wf * (next - w.c);
  m.block(3, 0, 3, 3) = std::sqrt(options.lambda) * (wk * -w.g);
  m.block(3, 3, 3, 3) = std::sqrt(options.lambda) * Eigen::MatrixXd(wk);
  y.segment(3, 3) = std::sqrt(options.lambda) * (wk * (w.h * u + w.d));
  m.block(6, 0, 3, 3) = Eigen::MatrixXd::Identity(3, 3) / options.prior_sigma;
  y.tail(3) = reference / options.prior_sigma;
  const Eigen::VectorXd x = m.colPivHouseholderQr().solve(y);
  EXPECT_TRUE(solved.summary.converged) << solved.summary.message;
  EXPECT_LT((solved.state - x.head(3)).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((solved.action - x.tail(3)).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(PastSolvers, RefuseBadInput) {
  const LinearGaussianWorld w = MakeWorld();
  EXPECT_THROW(SolveInverseDynamics(w.f, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d::Zero()),
               std::invalid_argument);
  Eigen::Vector3d bad(0, std::nan(""), 0);
  EXPECT_THROW(SolveInverseDynamics(w.f, bad, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               std::domain_error);
  EXPECT_THROW(SolveMapPast(w.f, &w.habits, 3, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(),
                            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace hpn::inference
