#include <gtest/gtest.h>

#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "test_util.h"

namespace hpn::models {
namespace {

// Mean held-out log-likelihood of operator k's actions under each habit model j.
Eigen::MatrixXd LogLikelihoodMatrix(const HabitModel& model, const Dataset& test) {
  const int k = model.num_operators();
  Eigen::MatrixXd out(k, k);
  for (int truth = 0; truth < k; ++truth) {
    const TransitionTable t =
        Filter(test, [truth](const Episode& e) { return e.operator_id == truth; }).Flatten();
    for (int j = 0; j < k; ++j) {
      out(truth, j) = model.LogLikelihood(j, t.states, t.commands, t.actions).mean();
    }
  }
  return out;
}

HabitModel Fit(const Dataset& train, bool pooled) {
  HabitTraining t;
  t.train.epochs = 20;
  HabitSpec spec;
  spec.pooled = pooled;
  return FitHabitModel(train, spec, t).model;
}

DatasetSplit FourOperators() {
  Arm7Options o;
  o.num_operators = 4;
  o.episodes_per_operator_task = 6;
  return Split(GenerateArm7(o, 1), SplitAxis::kEpisode, 0.25, 2);
}

TEST(HabitModel, OwnHabitExplainsHeldOutActionsBest) {
  const DatasetSplit split = FourOperators();
  const Eigen::MatrixXd ll = LogLikelihoodMatrix(Fit(split.train, false), split.test);
  for (int truth = 0; truth < 4; ++truth) {
    for (int j = 0; j < 4; ++j) {
      if (j != truth) {
        EXPECT_GT(ll(truth, truth), ll(truth, j)) << truth << " vs " << j << "\n" << ll;
      }
    }
  }
}

// The pooled model shares one network: its operator codes must still carry habit
// (own code beats the "any operator" prior), though less sharply than separate models.
TEST(HabitModel, PooledOperatorCodeBeatsPooledPrior) {
  const DatasetSplit split = FourOperators();
  const HabitModel model = Fit(split.train, true);
  const Eigen::MatrixXd ll = LogLikelihoodMatrix(model, split.test);
  int diagonal_wins = 0;
  for (int truth = 0; truth < 4; ++truth) {
    const TransitionTable t =
        Filter(split.test, [truth](const Episode& e) { return e.operator_id == truth; }).Flatten();
    const double any =
        model.LogLikelihood(HabitModel::kAnyOperator, t.states, t.commands, t.actions).mean();
    EXPECT_GT(ll(truth, truth), any) << "operator " << truth;
    Eigen::Index best = 0;
    ll.row(truth).maxCoeff(&best);
    diagonal_wins += best == truth;
  }
  EXPECT_GE(diagonal_wins, 3) << ll;
}

TEST(HabitModel, PooledPriorNeedsPooledModel) {
  std::mt19937_64 rng(0);
  const HabitModel per(7, 4, 7, 3, HabitSpec{}, rng);
  const Eigen::MatrixXd z = Eigen::MatrixXd::Zero(7, 2), u = Eigen::MatrixXd::Zero(4, 2);
  EXPECT_THROW(per.PredictBatch(HabitModel::kAnyOperator, z, u), std::invalid_argument);
  EXPECT_THROW(per.PredictBatch(3, z, u), std::invalid_argument);
  EXPECT_THROW(per.PredictBatch(0, z, Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
  const HabitModel pooled(7, 4, 7, 3, HabitSpec{{8}, Activation::kTanh, true}, rng);
  EXPECT_EQ(pooled.PredictBatch(HabitModel::kAnyOperator, z, u).rows(), 7);
}

TEST(HabitModel, LogLikelihoodRefusesNaN) {
  std::mt19937_64 rng(0);
  const HabitModel model(7, 4, 7, 2, HabitSpec{}, rng);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(7, 1);
  a(3, 0) = std::nan("");
  EXPECT_THROW(model.LogLikelihood(0, Eigen::MatrixXd::Zero(7, 1), Eigen::MatrixXd::Zero(4, 1), a),
               std::domain_error);
}

}  // namespace
}  // namespace hpn::models
