// The habit densities of docs/method.md §2 (Gaussian, mixture, flow): each is a density,
// the mixture with one component is the Gaussian, the flow matches an affine flow's
// closed form, the factors' gradients are right, the least-squares form minimises the
// same objective, files keep them, and on a small world the correct operator's prior
// beats a wrong one with each.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cost_check.h"
#include "hpn/inference/factors.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/error.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/networks/mixture_objective.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "small_models.h"
#include "test_util.h"

namespace hpn::models {
namespace {

HabitSpec MixtureSpec(int components) {
  HabitSpec spec;
  spec.hidden = {8};
  spec.density = HabitDensity::kMixture;
  spec.components = components;
  return spec;
}

// An untrained model of each density: its network's random outputs make a density of
// arbitrary means, scales and weights, which must still integrate to 1.
HabitModel SmallModel(HabitDensity density, int action_dim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  HabitSpec spec = MixtureSpec(3);
  spec.density = density;
  HabitModel model(2, 1, action_dim, 2, spec, rng);
  if (density == HabitDensity::kGaussian) model.set_noise(1, densities::DiagonalGaussian(Eigen::VectorXd::Constant(action_dim, 0.7)));
  return model;
}

// The integral of p(a | z, u, k) over a grid of actions around 0 (midpoint rule), read
// through the view (a flow's density is solved there).
double Integral(const HabitModel& model, int operator_id, double half_width, int points_per_dim) {
  const int d = model.action_dim();
  const double step = 2.0 * half_width / points_per_dim;
  const int64_t n = d == 1 ? points_per_dim : int64_t{points_per_dim} * points_per_dim;
  Eigen::MatrixXd actions(d, n);
  for (int64_t i = 0; i < n; ++i) {
    actions(0, i) = -half_width + step * (0.5 + static_cast<double>(i % points_per_dim));
    if (d == 2) actions(1, i) = -half_width + step * (0.5 + static_cast<double>(i / points_per_dim));
  }
  const Eigen::MatrixXd z = Eigen::Vector2d(0.3, -0.2).replicate(1, n), u = Eigen::MatrixXd::Constant(1, n, 0.5);
  return inference::HabitsView(model).LogLikelihood(operator_id, z, u, actions).array().exp().sum() *
         std::pow(step, d);
}

TEST(HabitDensities, EachIntegratesToOneIn1DAnd2D) {
  for (HabitDensity density : {HabitDensity::kGaussian, HabitDensity::kMixture, HabitDensity::kFlow}) {
    for (int d : {1, 2}) {
      for (uint64_t seed : {0, 1}) {
        const HabitModel model = SmallModel(density, d, seed);
        // A flow's density is one ODE solve per point: a coarser grid in 2-D.
        const int points = d == 1 ? 4000 : density == HabitDensity::kFlow ? 300 : 800;
        EXPECT_NEAR(Integral(model, 1, 12.0, points), 1.0, 2e-3) << ToString(density) << " d " << d << " seed " << seed;
      }
    }
  }
}

// A flow with no hidden layer and v = alpha x + B c + b (no t): x1 = e^alpha x0 + (e^alpha - 1) / alpha (B c + b),
// so from x0 ~ N(0, I), x1 ~ N(m, e^{2 alpha} I); the action is mean + scale * x1.
TEST(HabitDensities, FlowMatchesTheAffineClosedForm) {
  std::mt19937_64 rng(0);
  HabitSpec spec;
  spec.hidden = {};
  spec.density = HabitDensity::kFlow;
  spec.flow_tolerance = 1e-10;
  HabitModel model(2, 1, 2, 1, spec, rng);
  ASSERT_NE(model.get_if<FlowHabits>(), nullptr);
  FlowModel& flow = model.get_if<FlowHabits>()->mutable_flow(0);
  const double alpha = -0.6;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 2 + 1 + 3), b(2, 1);  // columns: x, t, c = [z; u]
  w.leftCols(2) = alpha * Eigen::Matrix2d::Identity();
  w.rightCols(3) << 0.5, -0.2, 0.3, 0.1, 0.4, -0.7;
  b << 0.2, -0.1;
  Eigen::VectorXd theta(w.size() + b.size());
  theta << Eigen::Map<Eigen::VectorXd>(w.data(), w.size()), b;
  flow.field.mutable_network().set_parameters(theta);
  flow.state = {Eigen::Vector2d(0.3, -0.4), Eigen::Vector2d(0.5, 2.0)};
  flow.condition = Normalizer::Identity(3);
  const Eigen::Vector2d z(0.7, -0.3), a(0.9, -1.6);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.4);
  Eigen::VectorXd c(3);
  c << z, u;
  const Eigen::Vector2d m = (std::exp(alpha) - 1.0) / alpha * (w.rightCols(3) * c + b);
  const Eigen::Vector2d x1 = (a - flow.state.mean).cwiseQuotient(flow.state.scale);
  const double expected = densities::DiagonalGaussian(Eigen::Vector2d::Constant(std::exp(alpha))).LogDensity(x1 - m) -
                          flow.state.scale.array().log().sum();
  const inference::HabitsView view(model);
  EXPECT_FALSE(view.is_gaussian());
  EXPECT_NEAR(view.LogLikelihood(0, z, u, a)[0], expected, 1e-6);
  // The batched scorer's evaluation, and the point prediction: the image of x0 = 0.
  inference::BatchedHabitFactor<float> batched(model, 0);
  Eigen::VectorXd l(1);
  batched.Evaluate(z.cast<float>(), u.cast<float>(), a.cast<float>(), l);
  EXPECT_NEAR(l[0], expected, 1e-4);
  EXPECT_TRUE(view.PredictBatch(0, z, u).isApprox(flow.state.mean + flow.state.scale.cwiseProduct(m), 1e-6));
  // No least-squares form: no derivatives, no bound.
  EXPECT_FALSE(view.has_derivatives());
  EXPECT_THROW(inference::HabitFactor(model, 0, u), std::invalid_argument);
  // The file keeps it.
  testing::TempDir dir;
  SaveHabitModel(model, {}, dir / "flow.json");
  const HabitModel back = LoadHabitModel(dir / "flow.json");
  EXPECT_EQ(back.density(), HabitDensity::kFlow);
  EXPECT_EQ(inference::HabitsView(back).LogLikelihood(0, z, u, a), view.LogLikelihood(0, z, u, a));
}

TEST(HabitDensities, MixtureOfOneComponentIsTheGaussian) {
  const densities::MixtureHead head(1, Eigen::Vector2d(0.01, 0.02));
  const Eigen::Vector2d mean(0.3, -1.2), log_scale(-0.5, 0.4), action(0.1, -0.4);
  Eigen::VectorXd y(5);
  y << 2.7, mean, log_scale;  // any logit: one component has weight 1
  const densities::DiagonalGaussian gaussian((head.min_sigma().array() + log_scale.array().exp()).matrix());
  EXPECT_NEAR(head.LogDensity(y.data(), action.data()), gaussian.LogDensity(action - mean), 1e-12);
  EXPECT_NEAR(head.LogDensityBlock(y, action)[0], gaussian.LogDensity(action - mean), 1e-12);
  Eigen::Vector2d point;
  head.Mean(y.data(), point.data());
  EXPECT_TRUE(point.isApprox(mean));
}

TEST(HabitDensities, MixtureGradientMatchesCentralDifferences) {
  const densities::MixtureHead head(3, Eigen::Vector2d(0.05, 0.1));
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd y(head.raw_dim(), 4), a(2, 4);
  for (Eigen::Index i = 0; i < y.size(); ++i) y.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  Eigen::MatrixXd gradient;
  const Eigen::VectorXd loss = head.NegativeLogDensityAndGradient(y, a, &gradient);
  EXPECT_TRUE(loss.isApprox(-head.LogDensityBlock(y, a)));
  const double step = 1e-6;
  for (Eigen::Index col = 0; col < y.cols(); ++col) {
    for (Eigen::Index row = 0; row < y.rows(); ++row) {
      Eigen::MatrixXd plus = y, minus = y;
      plus(row, col) += step;
      minus(row, col) -= step;
      const double numeric =
          (-head.LogDensityBlock(plus, a)[col] + head.LogDensityBlock(minus, a)[col]) / (2 * step);
      EXPECT_NEAR(gradient(row, col), numeric, 1e-6 * (1 + std::abs(numeric))) << row << ", " << col;
    }
  }
}

// The training objective's gradient with respect to the network's parameters, through
// the output normaliser TrainMixture sets (the actions scaled by 3 and shifted by 1).
TEST(HabitDensities, MixtureObjectiveGradientMatchesCentralDifferences) {
  std::mt19937_64 rng(1);
  MixtureHabits model(2, 1, 2, 1, MixtureSpec(2), rng);
  RegressionNetwork& network = model.mutable_network(0);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(3, 16), a(2, 16);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = 1.0 + 3.0 * normal(rng);
  densities::MixtureHead head = model.mixture_head(0);
  TrainOptions one_epoch;
  one_epoch.epochs = 1;
  TrainMixture(&network, &head, 0.01, x, a, Eigen::MatrixXd(), Eigen::MatrixXd(), 3, one_epoch);
  ASSERT_GT(network.output_normalizer().scale[head.mean_row(0, 0)], 1.0);  // the actions' scale, not the identity
  MixtureObjective objective(&network, head, x, a, Eigen::MatrixXd(), Eigen::MatrixXd());
  const std::vector<int64_t> batch = {0, 3, 5, 7, 11, 15};
  Eigen::VectorXd& theta = network.mutable_mlp().mutable_parameters();
  std::vector<Eigen::VectorXd> gradients = {Eigen::VectorXd::Zero(theta.size())};
  objective.Evaluate(batch, &gradients);
  std::vector<Eigen::VectorXd> unused = {Eigen::VectorXd::Zero(theta.size())};
  for (Eigen::Index i = 0; i < theta.size(); i += 7) {
    const double saved = theta[i], step = 1e-6;
    theta[i] = saved + step;
    const double plus = objective.Evaluate(batch, &unused);
    theta[i] = saved - step;
    const double minus = objective.Evaluate(batch, &unused);
    theta[i] = saved;
    const double numeric = (plus - minus) / (2 * step);
    EXPECT_NEAR(gradients[0][i], numeric, 1e-6 * (1 + std::abs(numeric))) << "parameter " << i;
  }
}

// The habit factor's least-squares form: -|w|^2 / 2 + c is the log-density, and its
// Jacobian (through the network, by autodiff) is right.
TEST(HabitDensities, MixtureFactorIsTheLogDensityAndItsJacobianIsRight) {
  const HabitModel model = SmallModel(HabitDensity::kMixture, 2, 3);
  const Eigen::Vector2d z(0.3, -0.1), a(0.4, 0.9);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, -0.6);
  const inference::HabitFactor factor(model, 1, u);
  EXPECT_FALSE(factor.is_gaussian());
  EXPECT_EQ(factor.num_residuals(), 1);
  const double expected = model.LogLikelihood(1, z, u, a)[0];
  EXPECT_NEAR(inference::LogLikelihood(factor, z.data(), a.data()), expected, 1e-9 * (1 + std::abs(expected)));
  EXPECT_LE(expected, model.get_if<MixtureHabits>()->LogDensityBound(1));
  hpn::testing::ExpectJacobiansMatchCentralDifferences(*inference::MakeCostFunction(factor),
                                                       {{z[0], z[1]}, {a[0], a[1]}});
  // The batched factor (the scorer's) in both precisions.
  inference::BatchedHabitFactor<double> batched(model, 1);
  inference::BatchedHabitFactor<float> batched32(model, 1);
  Eigen::VectorXd l(1), l32(1);
  batched.Evaluate(z, u, a, l);
  batched32.Evaluate(z.cast<float>(), u.cast<float>(), a.cast<float>(), l32);
  EXPECT_NEAR(l[0], expected, 1e-9 * (1 + std::abs(expected)));
  EXPECT_NEAR(l32[0], expected, 1e-4 * (1 + std::abs(expected)));
}

// The MAP past under a mixture habit at lambda != 1: Ceres' cost (lambda / 2 |w_hab|^2 by
// ScaledLoss, w_hab the square-root form) is -LogJoint up to LogNormalizer, and climbs it.
TEST(HabitDensities, MixtureMapPastMinimisesTheLogJoint) {
  const hpn::testing::SmallModels m;
  const TransitionTable t = m.data.Flatten();
  HabitTraining training;
  training.train.epochs = 3;
  const HabitModel g = FitHabitModel(m.data, MixtureSpec(2), training).model;
  inference::PastProblem problem(m.f, t.next_states.col(12));
  problem.WithHabit(g, 1, t.commands.col(12), 0.4).WithStatePrior(t.next_states.col(12), 0.1);
  const Eigen::VectorXd z0 = t.next_states.col(12), a0 = Eigen::VectorXd::Zero(t.actions.rows());
  const inference::SolvedPast solved = inference::SolvePast(problem, z0, a0);
  EXPECT_NEAR(-solved.summary.final_cost + problem.LogNormalizer(), problem.LogJoint(solved.state, solved.action),
              1e-6 * (1 + std::abs(problem.LogNormalizer())));
  EXPECT_NEAR(-solved.summary.initial_cost + problem.LogNormalizer(), problem.LogJoint(z0, a0),
              1e-6 * (1 + std::abs(problem.LogNormalizer())));
  EXPECT_GT(problem.LogJoint(solved.state, solved.action), problem.LogJoint(z0, a0));
}

TEST(HabitDensities, MixtureModelFileRoundTrips) {
  testing::TempDir dir;
  const Dataset data = testing::SmallArm7Dataset(2);
  HabitTraining training;
  training.train.epochs = 2;
  const HabitModel model = FitHabitModel(data, MixtureSpec(2), training).model;
  SaveHabitModel(model, {}, dir / "g.json");
  const HabitModel back = LoadHabitModel(dir / "g.json");
  EXPECT_EQ(back.density(), HabitDensity::kMixture);
  EXPECT_EQ(back.spec().components, 2);
  ASSERT_NE(back.get_if<MixtureHabits>(), nullptr);
  EXPECT_EQ(back.get_if<MixtureHabits>()->mixture_head(1).min_sigma(),
            model.get_if<MixtureHabits>()->mixture_head(1).min_sigma());
  const TransitionTable t = data.Flatten();
  EXPECT_EQ(back.LogLikelihood(1, t.states, t.commands, t.actions), model.LogLikelihood(1, t.states, t.commands, t.actions));
  // A floor that is not positive is refused, naming the field.
  nlohmann::json j = HabitModelToJson(model, {});
  j["component_min_sigma"][0][3] = -1.0;
  try {
    HabitModelFromJson(j, "g.json");
    ADD_FAILURE() << "a negative floor loaded";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("component_min_sigma[0]"), std::string::npos) << e.what();
  }
}

// Trained on a small world, the mixture and flow habits tell operators apart: the correct
// operator's prior beats a wrong one on held-out candidates (the scorer's batched path),
// and held-out episodes are identified above chance.
TEST(HabitDensities, TrainedMixtureAndFlowCorrectPriorBeatsAWrongOne) {
  Arm7Options o;
  o.num_operators = 3;
  o.episodes_per_operator_task = 6;
  const DatasetSplit split = Split(GenerateArm7(o, 5), SplitAxis::kEpisode, 0.25, 1);
  DynamicsTraining t;
  t.train.epochs = 20;
  t.train.learning_rate = 3e-3;
  const DynamicsModel f = FitDynamicsModel(split.train, {DynamicsKind::kResidual, {32, 32}}, t).model;
  HabitTraining h;
  h.train.epochs = 20;
  HabitSpec spec = MixtureSpec(3);
  spec.hidden = {32, 32};
  h.flow.iterations = 1500;
  for (HabitDensity density : {HabitDensity::kMixture, HabitDensity::kFlow}) {
    spec.density = density;
    const HabitModel g = FitHabitModel(split.train, spec, h).model;
    inference::ReverseScoringOptions options;
    options.num_trials = 150;
    const inference::ReverseScoringResult r = inference::ScoreReverse(f, g, std::nullopt, split.test, options);
    EXPECT_GT(r.win_rate, 0.5) << ToString(density);
    const inference::OperatorIdentification id = inference::IdentifyOperators(g, split.test);
    EXPECT_GT(id.top1, id.chance) << ToString(density);
  }
}

}  // namespace
}  // namespace hpn::models
