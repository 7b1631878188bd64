#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>

#include "hpn/inference/candidate_scorer.h"
#include "hpn/inference/factors.h"
#include "hpn/inference/log_joint.h"
#include "hpn/inference/past_solvers.h"
#include "small_models.h"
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

TEST(SolvePast, InverseDynamicsMatchesTheClosedForm) {
  const LinearGaussianWorld w = MakeWorld();
  const Eigen::Vector3d z(0.2, -0.4, 1.0), next(0.5, -0.1, 0.9);
  PastProblem problem(w.f, next);
  problem.FixState(z);
  const SolvedPast solved = SolvePast(problem, z, Eigen::Vector3d::Zero());
  const Eigen::Vector3d expected = w.b.lu().solve(next - w.a * z - w.c);
  EXPECT_TRUE(solved.summary.converged()) << solved.summary.message;
  EXPECT_TRUE(solved.summary.IsSolutionUsable());
  EXPECT_LT((solved.action - expected).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(solved.state, z);
}

TEST(SolveInverseDynamicsBatch, MatchesTheClosedFormAndOneByOneSolves) {
  const LinearGaussianWorld w = MakeWorld();
  Eigen::MatrixXd z = Eigen::MatrixXd::Random(3, 9), next = Eigen::MatrixXd::Random(3, 9);
  const std::vector<SolvedPast> batch = SolveInverseDynamicsBatch(w.f, z, next, Eigen::MatrixXd::Zero(3, 9));
  ASSERT_EQ(batch.size(), 9u);
  for (int i = 0; i < 9; ++i) {
    const Eigen::Vector3d expected = w.b.lu().solve(next.col(i) - w.a * z.col(i) - w.c);
    EXPECT_TRUE(batch[i].summary.converged()) << batch[i].summary.message;
    EXPECT_LT((batch[i].action - expected).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(batch[i].state, z.col(i));
  }
}

// On a trained nonlinear f the batch reaches targets within f's reach, as the one-by-one
// Ceres solves do.
TEST(SolveInverseDynamicsBatch, AgreesWithCeresOnANonlinearModel) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  const int n = 12;
  const Eigen::MatrixXd z = t.states.leftCols(n), a = t.actions.leftCols(n);
  const Eigen::MatrixXd next = m.f.PredictBatch(z, a);  // reachable: the action that made it is known
  const Eigen::MatrixXd guess = (next - z) / m.data.metadata.dt;
  const std::vector<SolvedPast> batch = SolveInverseDynamicsBatch(m.f, z, next, guess);
  for (int i = 0; i < n; ++i) {
    PastProblem problem(m.f, next.col(i));
    problem.FixState(z.col(i));
    const SolvedPast one = SolvePast(problem, z.col(i), guess.col(i));
    EXPECT_TRUE(batch[i].summary.converged()) << batch[i].summary.message;
    // Both fit z' to far below f's noise: the whitened residual is tiny.
    EXPECT_LT(problem.PhysicsMahalanobis2(z.col(i), batch[i].action), 1e-10);
    EXPECT_LT(problem.PhysicsMahalanobis2(z.col(i), one.action), 1e-10);
  }
}

// The MAP past of a linear-Gaussian model is a weighted least-squares solution.
TEST(SolvePast, MapMatchesTheClosedFormForLinearGaussian) {
  const LinearGaussianWorld w = MakeWorld();
  const Eigen::Vector3d next(0.5, -0.1, 0.9), reference(0.4, 0.0, 1.0);
  const Eigen::Vector2d u(0.2, -0.3);
  const double lambda = 0.7, prior_sigma = 0.5;
  PastProblem problem(w.f, next);
  problem.WithHabit(w.habits, 0, u, lambda).WithStatePrior(reference, prior_sigma);
  const SolvedPast solved = SolvePast(problem, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // Unknowns x = [z; a]; rows: physics, sqrt(lambda) * habit, prior, each whitened.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(9, 6);
  Eigen::VectorXd y(9);
  const Eigen::DiagonalMatrix<double, 3> wf(w.sigma_f.cwiseInverse()), wk(w.sigma_k.cwiseInverse());
  m.block(0, 0, 3, 3) = wf * w.a;
  m.block(0, 3, 3, 3) = wf * w.b;
  y.head(3) = wf * (next - w.c);
  m.block(3, 0, 3, 3) = std::sqrt(lambda) * (wk * -w.g);
  m.block(3, 3, 3, 3) = std::sqrt(lambda) * Eigen::MatrixXd(wk);
  y.segment(3, 3) = std::sqrt(lambda) * (wk * (w.h * u + w.d));
  m.block(6, 0, 3, 3) = Eigen::MatrixXd::Identity(3, 3) / prior_sigma;
  y.tail(3) = reference / prior_sigma;
  const Eigen::VectorXd x = m.colPivHouseholderQr().solve(y);
  EXPECT_TRUE(solved.summary.converged()) << solved.summary.message;
  EXPECT_LT((solved.state - x.head(3)).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((solved.action - x.tail(3)).cwiseAbs().maxCoeff(), 1e-7);
}

// lambda weighs the habit's log-likelihood: the MAP objective at the solution is the
// scorer's log joint of that past (same factors, same state prior), for every lambda.
TEST(SolvePast, MapObjectiveIsTheScorersLogJoint) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  const Eigen::VectorXd next = t.next_states.col(7), u = t.commands.col(7);
  const double prior_sigma = 0.1;
  for (double lambda : {0.5, 1.0, 2.0}) {
    PastProblem problem(m.f, next);
    problem.WithHabit(m.g, 1, u, lambda).WithStatePrior(next, prior_sigma);
    const SolvedPast p = SolvePast(problem, t.states.col(7), t.actions.col(7));
    ASSERT_TRUE(p.summary.IsSolutionUsable()) << p.summary.message;
    // Ceres' cost is -log joint up to the factors' constants.
    EXPECT_NEAR(-p.summary.final_cost + problem.LogNormalizer(), problem.LogJoint(p.state, p.action),
                1e-9 * (1 + std::abs(p.summary.final_cost)));
    // The scorer's side: the batched factors and LogJoint over this one candidate.
    CandidateSet set;
    set.states = p.state;
    set.actions = p.action;
    const CandidateScores s = CandidateScorer(m.f, m.g).Score({&set}, next, u).front();
    const Eigen::VectorXd habit = s.habit.row(1).transpose();
    const Eigen::VectorXd prior =
        Eigen::VectorXd::Constant(1, LogLikelihood(StatePriorFactor(next, prior_sigma), p.state.data(), nullptr));
    EXPECT_NEAR(LogJoint(s.physics, &habit, lambda, &prior)[0], problem.LogJoint(p.state, p.action),
                1e-7 * (1 + std::abs(problem.LogJoint(p.state, p.action))))
        << "lambda " << lambda;
  }
}

TEST(SolvePast, KeepsBounds) {
  const LinearGaussianWorld w = MakeWorld();
  PastProblem problem(w.f, Eigen::Vector3d(0.5, -0.1, 0.9));
  problem.FixState(Eigen::Vector3d(0.2, -0.4, 1.0))
      .WithBounds({{}, {}, Eigen::Vector3d::Constant(-0.1), Eigen::Vector3d::Constant(0.1)});
  const SolvedPast p = SolvePast(problem, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_TRUE((p.action.array().abs() <= 0.1 + 1e-12).all()) << p.action.transpose();
}

TEST(PastSolvers, RefuseBadInput) {
  const LinearGaussianWorld w = MakeWorld();
  EXPECT_THROW(PastProblem(w.f, Eigen::Vector2d::Zero()), std::invalid_argument);
  PastProblem problem(w.f, Eigen::Vector3d::Zero());
  EXPECT_THROW(problem.FixState(Eigen::Vector3d(0, std::nan(""), 0)), std::domain_error);
  EXPECT_THROW(problem.WithHabit(w.habits, 3, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(problem.WithStatePrior(Eigen::Vector3d::Zero(), 0.0), std::domain_error);
  EXPECT_THROW(problem.WithBounds({Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(), {}, {}}), std::domain_error);
  EXPECT_THROW(SolvePast(problem, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero()), std::invalid_argument);
  problem.InsideFeasibleSet();
  EXPECT_THROW(SolvePast(problem, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(SolvePastWithIpopt(PastProblem(w.f, Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Zero()),
               std::invalid_argument);  // no habit, no feasible set
}

// The habit-likely past inside F, against the KKT solution of the linear-Gaussian case.
struct LinearProblem {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2), b = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd g = -0.2 * Eigen::MatrixXd::Identity(2, 2), h = Eigen::MatrixXd::Ones(2, 1);
  Eigen::Vector2d c{0.0, 0.1}, d{0.3, -0.2}, sf{0.01, 0.02}, sk{0.2, 0.3};
  models::DynamicsModel f = hpn::testing::LinearDynamics(a, b, c, sf);
  models::HabitModel habits = hpn::testing::LinearHabits({g}, {h}, {d}, {sk});
  Eigen::Vector2d next{0.8, -0.3}, reference{0.2, 0.1};
  Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.4);

  PastProblem Problem(double prior_sigma) const {
    PastProblem p(f, next);
    p.WithHabit(habits, 0, u).WithStatePrior(reference, prior_sigma).InsideFeasibleSet(0.99);
    return p;
  }
};

// Minimise |J x - r|^2 / 2 s.t. |M x - y|^2 <= R: on the boundary the KKT conditions give
// (J'J + 2 mu M'M) x = J'r + 2 mu M'y, with mu found by bisection.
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
    return Eigen::VectorXd(
        (j.transpose() * j + 2 * mu * m.transpose() * m).ldlt().solve(j.transpose() * r + 2 * mu * m.transpose() * y));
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

TEST(SolvePastWithIpopt, SatisfiesTheConstraintAndMatchesTheClosedForm) {
  const LinearProblem p;
  const PastProblem problem = p.Problem(0.3);
  const SolvedPast solved = SolvePastWithIpopt(problem, p.reference, Eigen::Vector2d::Zero());
  ASSERT_TRUE(solved.summary.converged()) << solved.summary.message;
  const double radius2 = boost::math::quantile(boost::math::chi_squared(2), 0.99);
  EXPECT_NEAR(problem.feasible_set()->radius2(), radius2, 1e-12);
  EXPECT_TRUE(problem.feasible_set()->Contains(problem.PhysicsMahalanobis2(solved.state, solved.action), 1e-6));
  const Eigen::VectorXd expected = ClosedFormFeasiblePast(p, 0.3, radius2);
  EXPECT_LT((solved.state - expected.head(2)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((solved.action - expected.tail(2)).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(SolvePastWithIpopt, KeepsActionLimits) {
  const LinearProblem p;
  PastProblem problem = p.Problem(0.1);
  problem.WithBounds({{}, {}, Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.1, 0.1)});
  const SolvedPast solved = SolvePastWithIpopt(problem, p.reference, Eigen::Vector2d::Zero());
  EXPECT_TRUE((solved.action.array().abs() <= 0.1 + 1e-9).all()) << solved.action.transpose();
  EXPECT_TRUE(problem.feasible_set()->Contains(problem.PhysicsMahalanobis2(solved.state, solved.action), 1e-4))
      << solved.summary.message;
}

TEST(SolvePastWithIpopt, ReportsInfeasibleProblems) {
  const LinearProblem p;
  PastProblem problem = p.Problem(0.1);  // the state pinned far from any past of next
  problem.WithBounds({Eigen::Vector2d(5.0, 5.0), Eigen::Vector2d(5.0, 5.0), Eigen::Vector2d::Zero(),
                      Eigen::Vector2d::Zero()});
  const SolvedPast solved = SolvePastWithIpopt(problem, p.reference, Eigen::Vector2d::Zero());
  EXPECT_FALSE(solved.summary.converged());
  EXPECT_FALSE(solved.summary.message.empty());
}

}  // namespace
}  // namespace hpn::inference
