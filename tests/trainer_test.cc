#include <numeric>

#include <gtest/gtest.h>

#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/model_training.h"
#include "hpn/models/networks/regression_objective.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/rng.h"

namespace hpn::models {
namespace {

// A dataset whose physics is exactly z' = A z + B a + c.
Dataset LinearSystemDataset(const Eigen::MatrixXd& a_mat, const Eigen::MatrixXd& b_mat,
                            const Eigen::VectorXd& c, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Dataset d;
  DatasetMetadata& m = d.metadata;
  m.world = "linear";
  m.dt = 1.0;
  m.command_level = "oracle";
  m.state = {{"x0", "x1", "x2"}, {"m", "m", "m"}};
  m.action = {{"u0", "u1"}, {"N", "N"}};
  m.command = {{"c0"}, {"-"}};
  m.operator_names = {"op0"};
  m.task_names = {"task0"};
  for (int e = 0; e < 20; ++e) {
    Episode ep;
    ep.episode_id = e;
    const int t = 100;
    ep.states.resize(3, t);
    ep.actions.resize(2, t);
    ep.commands = Eigen::MatrixXd::Zero(1, t);
    for (int i = 0; i < t; ++i) {
      for (int j = 0; j < 3; ++j) ep.states(j, i) = StandardNormal(rng);
      for (int j = 0; j < 2; ++j) ep.actions(j, i) = StandardNormal(rng);
      ep.steps.push_back(i);
      ep.phases.push_back(0);
    }
    ep.next_states = (a_mat * ep.states + b_mat * ep.actions).colwise() + c;
    d.episodes.push_back(ep);
  }
  return d;
}

TEST(Trainer, RecoversAKnownLinearSystem) {
  Eigen::MatrixXd a_mat(3, 3), b_mat(3, 2);
  a_mat << 0.9, 0.1, 0.0, -0.2, 1.0, 0.3, 0.05, 0.0, 0.8;
  b_mat << 0.5, 0.0, 0.0, 1.0, -0.3, 0.2;
  const Eigen::Vector3d c(0.1, -0.2, 0.3);
  DynamicsTraining t;
  t.train.epochs = 150;
  t.train.batch_size = 64;
  t.train.learning_rate = 1e-2;
  t.train.final_learning_rate_fraction = 0.01;
  t.train.patience = 150;
  const DynamicsFit fit = FitDynamicsModel(LinearSystemDataset(a_mat, b_mat, c, 0),
                                           {DynamicsKind::kLinear}, t);
  // Read the law back out: f(0, 0) = c, and unit inputs give the columns of [A B].
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(3, 1), no_action = Eigen::MatrixXd::Zero(2, 1);
  const Eigen::VectorXd c_hat = fit.model.PredictBatch(zero, no_action);
  EXPECT_LT((c_hat - c).cwiseAbs().maxCoeff(), 1e-3);
  for (int j = 0; j < 3; ++j) {
    const Eigen::VectorXd column =
        fit.model.PredictBatch(Eigen::MatrixXd::Identity(3, 3).col(j), no_action) - c_hat;
    EXPECT_LT((column - a_mat.col(j)).cwiseAbs().maxCoeff(), 1e-3) << "A column " << j;
  }
  for (int j = 0; j < 2; ++j) {
    const Eigen::VectorXd column =
        fit.model.PredictBatch(zero, Eigen::MatrixXd::Identity(2, 2).col(j)) - c_hat;
    EXPECT_LT((column - b_mat.col(j)).cwiseAbs().maxCoeff(), 1e-3) << "B column " << j;
  }
  EXPECT_LT(fit.validation_mse, 1e-6);
}

// A quadratic bowl: the objective pulls each block to a target.
class Bowl : public Objective {
 public:
  explicit Bowl(std::vector<Eigen::VectorXd> targets, std::vector<Eigen::VectorXd*> x)
      : targets_(std::move(targets)), x_(std::move(x)) {}
  double Evaluate(const std::vector<int64_t>&, std::vector<Eigen::VectorXd>* g) override {
    double loss = 0;
    for (size_t b = 0; b < x_.size(); ++b) {
      loss += (*x_[b] - targets_[b]).squaredNorm();
      (*g)[b] += 2 * (*x_[b] - targets_[b]);
    }
    return loss;
  }
  double ValidationLoss() override { return std::nan(""); }

 private:
  std::vector<Eigen::VectorXd> targets_;
  std::vector<Eigen::VectorXd*> x_;
};

TEST(Trainer, ConstantBlockStaysBitExact) {
  Eigen::VectorXd frozen = Eigen::VectorXd::LinSpaced(5, -1, 1), free = Eigen::VectorXd::Zero(3);
  const Eigen::VectorXd before = frozen;
  Bowl bowl({Eigen::VectorXd::Constant(5, 7.0), Eigen::VectorXd::Constant(3, 2.0)}, {&frozen, &free});
  TrainOptions o;
  o.epochs = 2000;
  o.learning_rate = 0.05;
  o.validation_fraction = 0;
  MinimizeWithAdam({{&frozen, true}, {&free, false}}, 1, bowl, o);
  EXPECT_EQ(frozen, before);
  EXPECT_LT((free - Eigen::VectorXd::Constant(3, 2.0)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Trainer, SameSeedSameParameters) {
  const Eigen::MatrixXd a_mat = Eigen::MatrixXd::Identity(3, 3), b_mat = Eigen::MatrixXd::Ones(3, 2);
  const Dataset d = LinearSystemDataset(a_mat, b_mat, Eigen::Vector3d::Zero(), 1);
  DynamicsTraining t;
  t.train.epochs = 3;
  t.train.seed = 5;
  DynamicsSpec spec{DynamicsKind::kMlp, {16, 16}};
  const DynamicsFit a = FitDynamicsModel(d, spec, t);
  const DynamicsFit b = FitDynamicsModel(d, spec, t);
  EXPECT_EQ(a.model.network().mlp().parameters(), b.model.network().mlp().parameters());
  t.train.seed = 6;
  EXPECT_NE(FitDynamicsModel(d, spec, t).model.network().mlp().parameters(),
            a.model.network().mlp().parameters());
}

TEST(Trainer, RefusesBadOptions) {
  TrainOptions o;
  o.learning_rate = -1;
  EXPECT_THROW(o.Validate(), std::domain_error);
  o = TrainOptions{};
  o.batch_size = 0;
  EXPECT_THROW(o.Validate(), std::domain_error);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  Bowl bowl({x}, {&x});
  EXPECT_THROW(MinimizeWithAdam({{&x}}, 0, bowl, TrainOptions{}), std::invalid_argument);
}

// The hinge objective's gradient against central differences of its loss. A fresh
// objective with the same seed draws the same wrong actions, so the loss is a fixed
// function of the parameters.
TEST(Adam, CosineScheduleRunsFromTheRateToItsFinalFractionAndStaysThere) {
  TrainOptions o;
  o.learning_rate = 0.1;
  o.final_learning_rate_fraction = 0.05;
  EXPECT_DOUBLE_EQ(CosineLearningRate(o, 0, 11), 0.1);
  EXPECT_DOUBLE_EQ(CosineLearningRate(o, 5, 11), 0.1 * (0.05 + 0.95 * 0.5));  // half way: cos = 0
  EXPECT_DOUBLE_EQ(CosineLearningRate(o, 10, 11), 0.1 * 0.05);
  EXPECT_DOUBLE_EQ(CosineLearningRate(o, 30, 11), 0.1 * 0.05);
  o.final_learning_rate_fraction = 1.0;
  EXPECT_EQ(CosineLearningRate(o, 7, 11), 0.1);
}

// A first Adam step moves each value by lr g / (|g| + eps): about lr against the gradient.
// A block held fixed for a step neither moves nor counts that step, so its own first step
// later is a first step too (with a counted step its bias correction would shrink it).
TEST(Adam, AHeldBlockNeitherMovesNorCountsTheStep) {
  TrainOptions o;
  o.learning_rate = 0.01;
  o.final_learning_rate_fraction = 1.0;
  Adam adam(o, {2, 1}, 10);
  Eigen::VectorXd a = Eigen::Vector2d(1.0, -1.0), b = Eigen::VectorXd::Constant(1, 3.0);
  const Eigen::VectorXd ga = Eigen::Vector2d(0.5, -2.0), gb = Eigen::VectorXd::Constant(1, 4.0);
  adam.Step({{&ga, &a}, {&gb, nullptr}});
  EXPECT_NEAR(a[0], 1.0 - 0.01, 1e-9);
  EXPECT_NEAR(a[1], -1.0 + 0.01, 1e-9);
  EXPECT_EQ(b[0], 3.0);
  adam.Step({{&ga, &a}, {&gb, &b}});
  EXPECT_NEAR(b[0], 3.0 - 0.01, 1e-9);
  EXPECT_EQ(adam.steps_taken(), 2);
  const Eigen::VectorXd wrong = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(adam.Step({{&wrong, &a}, {&gb, nullptr}}), std::invalid_argument);
}

TEST(RegressionObjective, HingeGradientMatchesCentralDifferences) {
  std::mt19937_64 rng(3);
  RegressionNetwork net({{5, 6, 3}, Activation::kTanh}, 3, rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 8);
  const Eigen::MatrixXd y = Eigen::MatrixXd::Random(3, 8);
  net.FitNormalizers(x, y, 5);
  const Eigen::MatrixXd none;
  const WrongActionHinge hinge{0.7, 5.0, 3, 2};  // a wide margin keeps every sample active
  const std::vector<int64_t> batch = {0, 1, 2, 3, 4, 5, 6, 7};
  auto loss_at = [&](const Eigen::VectorXd& p, Eigen::VectorXd* gradient) {
    RegressionNetwork copy = net;
    copy.mutable_mlp().set_parameters(p);
    RegressionObjective objective(&copy.mutable_mlp(), StandardizedSamples<double>::From(copy, x, y), {}, hinge, 11,
                                  /*block_columns=*/3);
    std::vector<Eigen::VectorXd> g = {Eigen::VectorXd::Zero(p.size())};
    const double loss = objective.Evaluate(batch, &g);
    if (gradient) *gradient = g[0];
    return loss;
  };
  const Eigen::VectorXd p = net.mlp().parameters();
  Eigen::VectorXd analytic;
  loss_at(p, &analytic);
  for (int i = 0; i < p.size(); ++i) {
    Eigen::VectorXd plus = p, minus = p;
    plus[i] += 1e-6;
    minus[i] -= 1e-6;
    const double numeric = (loss_at(plus, nullptr) - loss_at(minus, nullptr)) / 2e-6;
    EXPECT_NEAR(analytic[i], numeric, 1e-6 * (1 + std::abs(numeric))) << "parameter " << i;
  }
}

// The objective's gradient of one batch, in Scalar, cut into blocks of block_columns.
template <typename Scalar>
Eigen::VectorXd BatchGradient(const RegressionNetwork& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                              int block_columns, double* loss) {
  Mlp<Scalar> mlp = net.mlp().Cast<Scalar>();
  BasicRegressionObjective<Scalar> objective(&mlp, StandardizedSamples<Scalar>::From(net, x, y), {},
                                             WrongActionHinge{0.5, 5.0, 3, 2}, 11, block_columns);
  std::vector<int64_t> batch(x.cols());
  std::iota(batch.begin(), batch.end(), 0);
  std::vector<typename Mlp<Scalar>::Vector> g = {Mlp<Scalar>::Vector::Zero(mlp.num_parameters())};
  *loss = objective.Evaluate(batch, &g);
  return g[0].template cast<double>();
}

// Blocks change only the order of the gradient's sum; float32 is the float64 gradient to
// float32's precision.
TEST(RegressionObjective, BlocksAndFloat32ChangeOnlyRounding) {
  std::mt19937_64 rng(5);
  RegressionNetwork net({{5, 16, 3}, Activation::kTanh}, 3, rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 40);
  const Eigen::MatrixXd y = Eigen::MatrixXd::Random(3, 40);
  net.FitNormalizers(x, y, 5);
  double whole_loss, blocked_loss, float_loss;
  const Eigen::VectorXd whole = BatchGradient<double>(net, x, y, 64, &whole_loss);
  const Eigen::VectorXd blocked = BatchGradient<double>(net, x, y, 7, &blocked_loss);
  const Eigen::VectorXd in_float = BatchGradient<float>(net, x, y, 7, &float_loss);
  EXPECT_NEAR(blocked_loss, whole_loss, 1e-14 * whole_loss);
  EXPECT_LT((blocked - whole).cwiseAbs().maxCoeff(), 1e-14 * whole.cwiseAbs().maxCoeff());
  EXPECT_NE(whole.norm(), 0.0);
  EXPECT_NEAR(float_loss, whole_loss, 1e-5 * whole_loss);
  EXPECT_LT((in_float - whole).cwiseAbs().maxCoeff(), 1e-5 * whole.cwiseAbs().maxCoeff());
}

// Ranks' shares of a minibatch sum to the whole batch's loss and gradient, hinge and all:
// the wrong actions are drawn over the whole batch on every rank.
TEST(RegressionObjective, SharesOfABatchSumToTheBatch) {
  std::mt19937_64 rng(5);
  RegressionNetwork net({{5, 16, 3}, Activation::kTanh}, 3, rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 41);
  const Eigen::MatrixXd y = Eigen::MatrixXd::Random(3, 41);
  net.FitNormalizers(x, y, 5);
  Mlp<double> mlp = net.mlp();
  const auto objective = [&] {
    return BasicRegressionObjective<double>(&mlp, StandardizedSamples<double>::From(net, x, y), {},
                                            WrongActionHinge{0.5, 5.0, 3, 2}, 11, 7);
  };
  std::vector<int64_t> batch(x.cols());
  std::iota(batch.begin(), batch.end(), 0);
  std::vector<Eigen::VectorXd> whole = {Eigen::VectorXd::Zero(mlp.num_parameters())};
  BasicRegressionObjective<double> one = objective();
  const double whole_loss = one.Evaluate(batch, &whole);
  for (int size : {2, 3, 5, 50}) {  // 50 ranks: nine have no column of the 41
    double loss = 0.0;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(mlp.num_parameters());
    for (int rank = 0; rank < size; ++rank) {
      BasicRegressionObjective<double> mine = objective();  // each rank's own, same seed
      std::vector<Eigen::VectorXd> g = {Eigen::VectorXd::Zero(mlp.num_parameters())};
      const RankShare share = ShareOf(static_cast<int64_t>(batch.size()), rank, size);
      loss += mine.EvaluateShare(batch, share.first, share.count, &g);
      sum += g[0];
    }
    EXPECT_NEAR(loss, whole_loss, 1e-13 * whole_loss) << size;
    EXPECT_LT((sum - whole[0]).cwiseAbs().maxCoeff(), 1e-13 * whole[0].cwiseAbs().maxCoeff()) << size;
  }
}

// Both precisions fit the linear system to float32's resolution.
TEST(Trainer, Float32AndFloat64FitTheSameLinearSystem) {
  Eigen::MatrixXd a_mat = Eigen::MatrixXd::Identity(3, 3) * 0.9, b_mat = Eigen::MatrixXd::Ones(3, 2) * 0.3;
  const Dataset data = LinearSystemDataset(a_mat, b_mat, Eigen::Vector3d(0.1, -0.2, 0.3), 1);
  double mse[2];
  for (int i = 0; i < 2; ++i) {
    DynamicsTraining t;
    t.train.epochs = 100;
    t.train.batch_size = 64;
    t.train.learning_rate = 1e-2;
    t.train.final_learning_rate_fraction = 0.01;
    t.train.patience = 100;
    t.train.precision = i == 0 ? Precision::kFloat32 : Precision::kFloat64;
    mse[i] = FitDynamicsModel(data, {DynamicsKind::kLinear}, t).validation_mse;
    EXPECT_LT(mse[i], 1e-6) << ToString(t.train.precision);
  }
}

}  // namespace
}  // namespace hpn::models
