// The state prior p(z) (docs/method.md §2): EM recovers a known mixture, the fit is a
// density and reproducible, and the scorer and the MAP problem read the same log joint.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cost_check.h"
#include "hpn/inference/candidate_scorer.h"
#include "hpn/inference/factors.h"
#include "hpn/inference/past_problem.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/inference/scoring_metrics.h"
#include "hpn/models/model_io.h"
#include "small_models.h"
#include "test_util.h"

namespace hpn::models {
namespace {

// 30% of the states around (-2, 1) with scales (0.3, 0.5), 70% around (1.5, -1) with (0.6, 0.2).
Eigen::MatrixXd TwoClusters(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  Eigen::MatrixXd x(2, n);
  for (int i = 0; i < n; ++i) {
    const bool first = uniform(rng) < 0.3;
    x(0, i) = first ? -2.0 + 0.3 * normal(rng) : 1.5 + 0.6 * normal(rng);
    x(1, i) = first ? 1.0 + 0.5 * normal(rng) : -1.0 + 0.2 * normal(rng);
  }
  return x;
}

StateDensityOptions TwoComponents() {
  StateDensityOptions o;
  o.components = 2;
  o.seed = 3;
  return o;
}

TEST(StateDensity, ExpectationMaximisationRecoversAKnownMixture) {
  const StateDensityFit fit = FitStateDensity(TwoClusters(6000, 1), TwoComponents());
  EXPECT_TRUE(fit.converged);
  // Read the components back off the head's output: [logits; means; log-scales].
  const Eigen::VectorXd& y = fit.density.parameters();
  const Eigen::VectorXd floor = fit.density.head().min_sigma();
  const int first = y[2] < y[4] ? 0 : 1;  // the component whose mean's x is lower
  const double w0 = std::exp(y[first]) / (std::exp(y[0]) + std::exp(y[1]));
  EXPECT_NEAR(w0, 0.3, 0.02);
  EXPECT_NEAR(y[2 + 2 * first], -2.0, 0.05);
  EXPECT_NEAR(y[2 + 2 * first + 1], 1.0, 0.05);
  EXPECT_NEAR(floor[0] + std::exp(y[6 + 2 * first]), 0.3, 0.03);
  EXPECT_NEAR(floor[1] + std::exp(y[6 + 2 * (1 - first) + 1]), 0.2, 0.02);
}

TEST(StateDensity, IsADensityAndReproducible) {
  const Eigen::MatrixXd x = TwoClusters(2000, 2);
  const densities::StateDensity density = FitStateDensity(x, TwoComponents()).density;
  const int n = 600;
  const double low = -5.0, step = 10.0 / n;
  Eigen::MatrixXd grid(2, int64_t{n} * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) grid.col(int64_t{i} * n + j) << low + step * (i + 0.5), low + step * (j + 0.5);
  }
  EXPECT_NEAR(density.LogDensity(grid).array().exp().sum() * step * step, 1.0, 2e-3);
  EXPECT_EQ(FitStateDensity(x, TwoComponents()).density.parameters(), density.parameters());
  EXPECT_LE(density.LogDensity(x).maxCoeff(), density.LogDensityBound());
  // The file keeps it bit for bit.
  testing::TempDir dir;
  SaveStateDensity(density, {}, dir / "prior.json");
  EXPECT_EQ(LoadStateDensity(dir / "prior.json").LogDensity(x), density.LogDensity(x));
}

TEST(StateDensity, RefusesTooFewStatesAndNaN) {
  EXPECT_THROW(FitStateDensity(Eigen::MatrixXd::Zero(2, 1), TwoComponents()), std::invalid_argument);
  Eigen::MatrixXd x = TwoClusters(50, 3);
  x(1, 7) = std::nan("");
  EXPECT_THROW(FitStateDensity(x, TwoComponents()), std::domain_error);
}

// The scorer's log joint of a candidate and the MAP problem's at the same (z, a) are one
// number: l_phys + lambda l_hab(k) + l_prior, with the same state prior.
TEST(StateDensity, ScorerAndMapProblemReadOneLogJoint) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  StateDensityOptions o;
  o.components = 3;
  const densities::StateDensity prior = FitStateDensity(t.states, o).density;
  const inference::CandidateScorer scorer(m.f, m.g, std::nullopt, Precision::kFloat64, nullptr, &prior);
  inference::CandidateSet set;
  set.states = t.states.middleCols(10, 4);
  set.actions = t.actions.middleCols(10, 4);
  set.true_index = 0;
  const std::vector<inference::CandidateScores> scores = scorer.Score({&set}, t.next_states.col(10), t.commands.col(10));
  ASSERT_EQ(scores[0].state_prior.size(), 4);
  const double lambda = 0.5;
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd z = set.states.col(i), a = set.actions.col(i);
    inference::PastProblem problem(m.f, t.next_states.col(10));
    problem.WithHabit(m.g, 1, t.commands.col(10), lambda).WithStateDensity(prior);
    const double scorer_joint = scores[0].physics[i] + lambda * scores[0].habit(1, i) + scores[0].state_prior[i];
    EXPECT_NEAR(problem.LogJoint(z, a), scorer_joint, 1e-8 * (1 + std::abs(scorer_joint))) << i;
    EXPECT_NEAR(scores[0].state_prior[i], prior.LogDensity(Eigen::MatrixXd(z))[0], 1e-12);
  }
  // Ceres minimises exactly -LogJoint up to its constant, and climbs it.
  inference::PastProblem problem(m.f, t.next_states.col(10));
  problem.WithHabit(m.g, 1, t.commands.col(10), lambda).WithStateDensity(prior);
  const Eigen::VectorXd z0 = t.next_states.col(10), a0 = Eigen::VectorXd::Zero(t.actions.rows());
  const inference::SolvedPast solved = inference::SolvePast(problem, z0, a0);
  EXPECT_NEAR(-solved.summary.final_cost + problem.LogNormalizer(), problem.LogJoint(solved.state, solved.action),
              1e-6 * (1 + std::abs(problem.LogNormalizer())));
  EXPECT_GT(problem.LogJoint(solved.state, solved.action), problem.LogJoint(z0, a0));
  // The density factor's Jacobian.
  const inference::StatePriorFactor factor(prior);
  std::vector<double> state(z0.data(), z0.data() + z0.size());
  hpn::testing::ExpectJacobiansMatchCentralDifferences(*inference::MakeCostFunction(factor), {state});
}

// With a state prior every prior choice's posterior includes it, physics alone too.
TEST(StateDensity, EveryPriorChoiceReadsTheStatePrior) {
  inference::CandidateScores s;
  s.physics = Eigen::Vector2d::Zero();
  s.mahalanobis2 = Eigen::Vector2d::Zero();
  s.habit = Eigen::MatrixXd::Zero(2, 2);
  s.state_prior = Eigen::Vector2d(std::log(3.0), 0.0);
  const inference::TrialRecord r = inference::EvaluateTrial(s, 0, 0, 1.0, inference::FeasibleSet(2, 0.99));
  EXPECT_NEAR(r.mass_physics_only, 0.75, 1e-12);
  EXPECT_NEAR(r.mass_correct_habit, 0.75, 1e-12);
  EXPECT_EQ(inference::SelectCandidates(s, {1}).state_prior.size(), 1);
}

}  // namespace
}  // namespace hpn::models
