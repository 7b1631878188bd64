#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include "hpn/inference/factors.h"
#include "hpn/inference/posterior.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "small_models.h"
#include "test_models.h"

namespace hpn::inference {
namespace {

using hpn::testing::SmallModels;

TEST(CandidateScorer, BatchScoresEqualTheFactors) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  CandidateOptions options;
  options.num_candidates = 6;
  options.generators = ParseCandidateGenerators("dataset,shuffled,other_operator,feasible,map");
  const CandidateSampler sampler(pool, m.f, m.pooled, m.data.metadata.dt, options);
  std::mt19937_64 rng(1);
  const CandidateSet set = sampler.Sample(10, rng);
  ASSERT_EQ(set.size(), 6);
  EXPECT_EQ(set.states.col(set.true_index), pool.states.col(10));
  const auto scores = CandidateScorer(m.f, m.g, m.pooled).Score({&set}, pool.next_states.col(10), pool.commands.col(10));
  const PhysicsFactor physics(m.f, pool.next_states.col(10));
  const FeasibleSet feasible(7);
  for (int i = 0; i < set.size(); ++i) {
    const Eigen::VectorXd z = set.states.col(i), a = set.actions.col(i);
    const double l = LogLikelihood(physics, z.data(), a.data());
    EXPECT_NEAR(scores[0].physics[i], l, 1e-8 * (1 + std::abs(l)));
    EXPECT_NEAR(physics.noise().LogDensityOfMahalanobis2(scores[0].mahalanobis2[i]), l, 1e-8 * (1 + std::abs(l)));
    for (int k = 0; k < m.g.num_operators(); ++k) {
      const HabitFactor factor(m.g, k, pool.commands.col(10));
      EXPECT_NEAR(scores[0].habit(k, i), LogLikelihood(factor, z.data(), a.data()), 1e-8);
    }
    const HabitFactor factor(m.pooled, kAnyOperator, pool.commands.col(10));
    EXPECT_NEAR(scores[0].pooled[i], LogLikelihood(factor, z.data(), a.data()), 1e-8);
  }
}

TEST(CandidateScorer, FloatAgreesWithDoubleAndFoldingIsExact) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  CandidateOptions options;
  options.num_candidates = 16;
  const CandidateSampler sampler(pool, m.f, std::nullopt, m.data.metadata.dt, options);
  std::mt19937_64 rng(2);
  std::vector<CandidateSet> sets = {sampler.Sample(3, rng), sampler.Sample(40, rng)};
  const std::vector<const CandidateSet*> pointers = {&sets[0], &sets[1]};
  Eigen::MatrixXd next(7, 2), u(4, 2);
  next << pool.next_states.col(3), pool.next_states.col(40);
  u << pool.commands.col(3), pool.commands.col(40);
  const auto f64 = CandidateScorer(m.f, m.g, m.pooled, Precision::kFloat64).Score(pointers, next, u);
  const auto f32 = CandidateScorer(m.f, m.g, m.pooled, Precision::kFloat32).Score(pointers, next, u);
  for (int i = 0; i < 2; ++i) {
    // Folding the normalisers into the layers changes nothing but rounding.
    const Eigen::VectorXd direct = m.f.LogLikelihood(sets[i].states, sets[i].actions,
                                                     next.col(i).replicate(1, 16));
    EXPECT_LT((f64[i].physics - direct).cwiseAbs().maxCoeff(), 1e-8 * (1 + direct.cwiseAbs().maxCoeff()));
    const Posterior p64 = Posterior::FromLogJoint(f64[i].physics + f64[i].habit.row(1).transpose());
    const Posterior p32 = Posterior::FromLogJoint(f32[i].physics + f32[i].habit.row(1).transpose());
    EXPECT_EQ(p64.Argmax(), p32.Argmax());
    EXPECT_LT((p64.log_probabilities() - p32.log_probabilities()).cwiseAbs().maxCoeff(), 1e-2);
    EXPECT_LT((f64[i].pooled - f32[i].pooled).cwiseAbs().maxCoeff(),
              1e-4 * (1 + f64[i].pooled.cwiseAbs().maxCoeff()));
  }
}

// Three hand-made candidates under linear-Gaussian models: the posterior is the
// normalised product of Gaussian densities, computed here without logs.
TEST(CandidateScorer, PosteriorMatchesBruteForceEnumeration) {
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::Vector2d sf(0.5, 0.4), sk(0.6, 0.7);
  const models::DynamicsModel f = hpn::testing::LinearDynamics(eye, eye, Eigen::Vector2d::Zero(), sf);
  const models::HabitModel g = hpn::testing::LinearHabits({-0.5 * eye}, {Eigen::MatrixXd::Ones(2, 1)},
                                                          {Eigen::Vector2d::Zero()}, {sk});
  CandidateSet set;
  set.states.resize(2, 3);
  set.actions.resize(2, 3);
  set.states << 0.0, 0.3, -0.2, 0.1, 0.0, 0.4;
  set.actions << 0.5, 0.2, 0.9, 0.4, 0.6, -0.1;
  const Eigen::Vector2d next(0.6, 0.5);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.3);
  const auto scores = CandidateScorer(f, g).Score({&set}, next, u);
  auto density = [](const Eigen::Vector2d& x, const Eigen::Vector2d& mean, const Eigen::Vector2d& s) {
    return std::exp(-0.5 * (x - mean).cwiseQuotient(s).squaredNorm()) / (2 * M_PI * s[0] * s[1]);
  };
  Eigen::Vector3d joint, physics_only;
  for (int m = 0; m < 3; ++m) {
    const Eigen::Vector2d z = set.states.col(m), a = set.actions.col(m);
    physics_only[m] = density(next, z + a, sf);
    joint[m] = physics_only[m] * density(a, -0.5 * z + Eigen::Vector2d::Constant(0.3), sk);
  }
  const Posterior p = Posterior::FromLogJoint(scores[0].physics + scores[0].habit.row(0).transpose());
  const Posterior q = Posterior::FromLogJoint(scores[0].physics);
  for (int m = 0; m < 3; ++m) {
    EXPECT_NEAR(p.Mass(m), joint[m] / joint.sum(), 1e-12);
    EXPECT_NEAR(q.Mass(m), physics_only[m] / physics_only.sum(), 1e-12);
  }
}

TEST(ScoreReverse, SameSeedSameReportForAnyThreadCount) {
  const SmallModels m;
  ReverseScoringOptions options;
  options.num_trials = 40;
  options.chunk_size = 7;
  options.candidates.num_candidates = 8;
  options.seed = 5;
  std::string one, two;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = ScoreReverse(m.f, m.g, m.pooled, m.data, options).ToJson().dump();
  }
  {
    tbb::global_control pair(tbb::global_control::max_allowed_parallelism, 2);
    two = ScoreReverse(m.f, m.g, m.pooled, m.data, options).ToJson().dump();
  }
  EXPECT_EQ(one, two);
  options.seed = 6;
  EXPECT_NE(ScoreReverse(m.f, m.g, m.pooled, m.data, options).ToJson().dump(), one);
}

// A physics density other than f's Gaussian (where a flow plugs in) replaces l_phys.
TEST(ScoreReverse, PhysicsLikelihoodPlugsIn) {
  const SmallModels m;
  ReverseScoringOptions options;
  options.num_trials = 30;
  options.candidates.num_candidates = 8;
  const ReverseScoringResult gaussian = ScoreReverse(m.f, m.g, std::nullopt, m.data, options);
  options.physics = [&m](const Eigen::MatrixXd& z, const Eigen::MatrixXd& a, const Eigen::MatrixXd& next) {
    return m.f.LogLikelihood(z, a, next);
  };
  const ReverseScoringResult same = ScoreReverse(m.f, m.g, std::nullopt, m.data, options);
  EXPECT_NEAR(same.mass_gt_physics_only, gaussian.mass_gt_physics_only, 1e-9);  // up to rounding
  EXPECT_NEAR(same.mass_gt_correct_habit, gaussian.mass_gt_correct_habit, 1e-9);
  options.physics = [](const Eigen::MatrixXd& z, const Eigen::MatrixXd&, const Eigen::MatrixXd&) {
    return Eigen::VectorXd::Zero(z.cols()).eval();  // flat: physics says nothing
  };
  const ReverseScoringResult flat = ScoreReverse(m.f, m.g, std::nullopt, m.data, options);
  EXPECT_NEAR(flat.mass_gt_physics_only, 1.0 / 8, 1e-12);
  EXPECT_EQ(flat.gt_feasible, gaussian.gt_feasible);  // F is still f's region
  options.physics = [](const Eigen::MatrixXd& z, const Eigen::MatrixXd&, const Eigen::MatrixXd&) {
    return Eigen::VectorXd::Zero(z.cols() - 1).eval();
  };
  EXPECT_THROW(ScoreReverse(m.f, m.g, std::nullopt, m.data, options), std::invalid_argument);
}

TEST(ScoreReverse, RefusesBadInput) {
  SmallModels m;
  ReverseScoringOptions options;
  options.num_trials = 10;
  options.candidates.num_candidates = 1;
  EXPECT_THROW(ScoreReverse(m.f, m.g, std::nullopt, m.data, options), std::invalid_argument);
  options.candidates.num_candidates = 4;
  options.candidates.generators.clear();
  EXPECT_THROW(ScoreReverse(m.f, m.g, std::nullopt, m.data, options), std::invalid_argument);
  options.candidates.generators = {CandidateGenerator::kShuffled};
  // A habit model that knows fewer operators than the data.
  std::mt19937_64 rng(0);
  const models::HabitModel two(7, 4, 7, 2, {}, rng);
  EXPECT_THROW(ScoreReverse(m.f, two, std::nullopt, m.data, options), std::invalid_argument);
  // Dimensions that disagree with the data.
  const models::HabitModel wide(7, 5, 7, 3, {}, rng);
  EXPECT_THROW(ScoreReverse(m.f, wide, std::nullopt, m.data, options), std::invalid_argument);
  // A model that returns NaN.
  m.f.mutable_network().mutable_mlp().mutable_parameters()[0] = std::nan("");
  EXPECT_THROW(ScoreReverse(m.f, m.g, std::nullopt, m.data, options), std::domain_error);
  EXPECT_THROW(ParseCandidateGenerators("dataset,psychic"), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::inference
