#include <tbb/global_control.h>

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "hpn/inference/factors.h"
#include "hpn/inference/posterior.h"
#include "hpn/inference/physics_factor.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/rng.h"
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
  const CandidateSampler sampler(pool, m.f, m.pooled, ActionGuess::FromMetadata(m.data.metadata), options);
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
  const CandidateSampler sampler = m.Sampler(pool, options);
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
    // float32 rounding is relative: 1e-4 of |log p| (a candidate physics rules out by
    // 6e4 nats may differ by 1e-2; the plausible ones, |log p| ~ 1, agree to 2e-4).
    const Eigen::ArrayXd gap = (p64.log_probabilities() - p32.log_probabilities()).array().abs();
    const Eigen::ArrayXd scale = 1.0 + p64.log_probabilities().array().abs();
    EXPECT_LT((gap / scale).maxCoeff(), 1e-4);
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

// The held-out habit log-likelihood is the mean over transitions under their own operator.
TEST(OwnOperatorLogLikelihood, IsTheMeanUnderEachTransitionsOperator) {
  const SmallModels m;
  const TransitionTable t = m.data.Flatten();
  double sum = 0.0;
  for (int64_t i = 0; i < t.size(); ++i) {
    sum += m.g.LogLikelihood(t.operator_ids[i], t.states.col(i), t.commands.col(i), t.actions.col(i))[0];
  }
  EXPECT_NEAR(OwnOperatorLogLikelihood(m.g, m.data), sum / static_cast<double>(t.size()), 1e-9 * (1 + std::abs(sum)));
}

// One scoring pass read at several habit weights is ScoreReverse at each of them.
TEST(ScoreReverse, AtLambdasIsScoreReverseAtEach) {
  const SmallModels m;
  ReverseScoringOptions options;
  options.num_trials = 30;
  options.candidates.num_candidates = 8;
  const std::vector<double> lambdas = {0.0, 0.5, 2.0};
  const std::vector<ReverseScoringResult> all = ScoreReverseAtLambdas(m.f, m.g, m.pooled, m.data, options, lambdas);
  ASSERT_EQ(all.size(), lambdas.size());
  for (size_t l = 0; l < lambdas.size(); ++l) {
    options.lambda = lambdas[l];
    EXPECT_EQ(all[l].ToJson().dump(), ScoreReverse(m.f, m.g, m.pooled, m.data, options).ToJson().dump()) << lambdas[l];
  }
  EXPECT_NE(all[1].ToJson().dump(), all[2].ToJson().dump());
  EXPECT_THROW(ScoreReverseAtLambdas(m.f, m.g, m.pooled, m.data, options, {}), std::invalid_argument);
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

// Each generator alone: its trials are the full trials restricted to the truth and that
// generator's candidates, renormalised; the baselines follow their definitions.
TEST(ScoreReverse, ByGeneratorAndBaselinesFollowTheirDefinitions) {
  const SmallModels m;
  ReverseScoringOptions options;
  options.num_trials = 30;
  options.candidates.num_candidates = 10;
  options.candidates.generators = {CandidateGenerator::kDataset, CandidateGenerator::kShuffled,
                                   CandidateGenerator::kFeasible};
  const ReverseScoringResult r = ScoreReverse(m.f, m.g, m.pooled, m.data, options);
  ASSERT_EQ(r.by_generator.size(), 3u);
  EXPECT_EQ(r.by_generator[0].generator, "dataset");
  // Nine slots in turn: three each, plus the truth.
  for (const GeneratorScoring& g : r.by_generator) {
    EXPECT_EQ(g.result.num_candidates, 4);
    EXPECT_EQ(g.result.trials.size(), 0u);  // the parent keeps the trial records
  }
  EXPECT_GT(r.physics_calibration, 0.5);

  // Recompute the dataset generator's physics-only mass from scratch: the same targets and
  // candidate sets (one chunk: the streams ScoreReverse documents), the truth and the
  // dataset candidates kept, the physics scores renormalised over them.
  const TransitionTable table = m.data.Flatten();
  std::vector<int64_t> targets(table.size());
  std::iota(targets.begin(), targets.end(), 0);
  std::mt19937_64 target_rng(DeriveSeed(options.seed, 0));
  Shuffle(targets, target_rng);
  targets.resize(options.num_trials);
  std::mt19937_64 chunk_rng(DeriveSeed(options.seed, 1));
  const CandidateSampler sampler(table, m.f, m.pooled, ActionGuess::FromMetadata(m.data.metadata), options.candidates);
  const std::vector<CandidateSet> sets = sampler.SampleChunk(targets, chunk_rng);
  double mass = 0.0;
  for (size_t t = 0; t < sets.size(); ++t) {
    std::vector<double> l;
    double truth = 0.0;
    for (int i = 0; i < sets[t].size(); ++i) {
      if (i != sets[t].true_index && sets[t].sources[i] != static_cast<int>(CandidateGenerator::kDataset)) continue;
      const PhysicsFactor physics(m.f, table.next_states.col(targets[t]));
      l.push_back(LogLikelihood(physics, sets[t].states.col(i).data(), sets[t].actions.col(i).data()));
      if (i == sets[t].true_index) truth = l.back();
    }
    const Eigen::ArrayXd log_joint = Eigen::Map<const Eigen::ArrayXd>(l.data(), static_cast<Eigen::Index>(l.size()));
    const double log_sum = log_joint.maxCoeff() + std::log((log_joint - log_joint.maxCoeff()).exp().sum());
    mass += std::exp(truth - log_sum);
  }
  EXPECT_NEAR(r.by_generator[0].result.mass_gt_physics_only, mass / sets.size(), 1e-8);
  const nlohmann::json j = r.ToJson();
  EXPECT_TRUE(j["by_generator"]["feasible"].contains("mass_lift"));
  EXPECT_FALSE(j["by_generator"]["feasible"].contains("num_trials"));
}

TEST(ScoringMetrics, EffectiveChanceCountsTheFeasibleCandidatesAndTheTruth) {
  CandidateScores s;
  s.physics = Eigen::Vector4d(-1, -2, -3, -4);
  s.habit = Eigen::MatrixXd::Zero(2, 4);
  // Candidates 0 and 2 inside F (chi2_{1, 0.99} = 6.63), 1 and 3 outside; the truth is 3.
  s.mahalanobis2 = Eigen::Vector4d(1.0, 50.0, 2.0, 40.0);
  const FeasibleSet feasible(1, 0.99);
  EXPECT_DOUBLE_EQ(EvaluateTrial(s, 3, 0, 1.0, feasible).effective_chance, 1.0 / 3);
  EXPECT_DOUBLE_EQ(EvaluateTrial(s, 0, 0, 1.0, feasible).effective_chance, 1.0 / 2);
  const CandidateScores picked = SelectCandidates(s, {3, 1});
  EXPECT_EQ(picked.physics, Eigen::Vector2d(-4, -2));
  EXPECT_EQ(picked.mahalanobis2, Eigen::Vector2d(40, 50));
  EXPECT_EQ(picked.habit.cols(), 2);
  EXPECT_DOUBLE_EQ(EvaluateTrial(picked, 0, 0, 1.0, feasible).effective_chance, 1.0);
}

// physics_calibration: the share of the scored set's true transitions inside F. f's own
// training data is inside about as often as F's coverage says; with the next states
// moved by 50 noise sigmas, none is.
TEST(ScoreReverse, PhysicsCalibrationFallsOffDistribution) {
  const SmallModels m;
  const TransitionTable table = m.data.Flatten();
  const FeasibleSet feasible(7, 0.99);
  EXPECT_GT(PhysicsCalibration(m.f, table, feasible), 0.8);
  TransitionTable moved = table;
  moved.next_states.colwise() += 50.0 * m.f.noise().sigma();
  EXPECT_EQ(PhysicsCalibration(m.f, moved, feasible), 0.0);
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
