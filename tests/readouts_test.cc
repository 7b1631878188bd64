// The physics-facing readouts of docs/method.md §3 on a small arm7 world with trained models.
#include <gtest/gtest.h>

#include "hpn/inference/fingerprint.h"
#include "hpn/inference/interventions.h"
#include "hpn/inference/multistep.h"
#include "hpn/models/dynamics/louo.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "test_util.h"

namespace hpn::inference {
namespace {

class ReadoutsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    models::Arm7Options o = testing::SmallArm7Options();
    o.num_operators = 4;
    o.episodes_per_operator_task = 3;
    o.steps_per_episode = 40;
    data_ = new Dataset(models::GenerateArm7(o, 11));
    split_ = new DatasetSplit(Split(*data_, SplitAxis::kEpisode, 0.3, 2));
    models::DynamicsTraining training;
    training.train.epochs = 40;
    f_ = new models::DynamicsModel(
        models::FitDynamicsModel(split_->train, {models::DynamicsKind::kResidual, {64, 64}}, training).model);
  }
  static void TearDownTestSuite() {
    delete f_;
    delete split_;
    delete data_;
  }
  static Dataset* data_;
  static DatasetSplit* split_;
  static models::DynamicsModel* f_;
};
Dataset* ReadoutsTest::data_ = nullptr;
DatasetSplit* ReadoutsTest::split_ = nullptr;
models::DynamicsModel* ReadoutsTest::f_ = nullptr;

TEST_F(ReadoutsTest, EveryInterventionHurtsAndSwapUserLessThanShuffle) {
  const InterventionReport r = RunInterventions(*f_, split_->test.Flatten(), {});
  EXPECT_GT(r.shuffle.ratio, 10.0);
  EXPECT_GT(r.mix.ratio, 10.0);
  EXPECT_GT(r.zero.ratio, 10.0);
  EXPECT_GT(r.swap_user.ratio, 3.0);
  // Unlike the paper (swap_user ~ shuffle on RH20T), arm7's operators head for the same
  // waypoint on a task phase, so another operator's action at a matched state is nearer
  // the truth than a random one: swap_user hurts, but less than shuffle.
  EXPECT_LT(r.swap_user.ratio, r.shuffle.ratio);
  EXPECT_EQ(r.shuffle.errors_true.size(), static_cast<size_t>(split_->test.num_transitions()));
  const nlohmann::json j = r.ToJson();
  for (const char* key : {"shuffle", "mix", "swap_user", "zero"}) EXPECT_TRUE(j["ratios"][key].is_number()) << key;
}

TEST_F(ReadoutsTest, SwapUserNeedsAnotherOperator) {
  const Dataset one = Filter(split_->test, [](const Episode& e) { return e.operator_id == 0; });
  EXPECT_THROW(SwapUserRatio(*f_, one.Flatten()), std::invalid_argument);
}

TEST_F(ReadoutsTest, MultistepRatiosStayAboveOne) {
  const MultistepResult r = MultistepRatios(*f_, split_->test, {{1, 5, 10}, 500, 0});
  ASSERT_EQ(r.horizons.size(), 3u);
  for (const MultistepHorizon& h : r.horizons) {
    EXPECT_GT(h.ratio, 1.0) << "H = " << h.horizon;
    ASSERT_EQ(h.errors_true.size(), static_cast<size_t>(h.windows));
    EXPECT_EQ(h.starts.size(), h.errors_shuffled.size());
  }
  // True-action error compounds with the horizon.
  EXPECT_LT(r.horizons[0].mse_true, r.horizons[2].mse_true);
  EXPECT_THROW(MultistepRatios(*f_, split_->test, {{1000}, 10, 0}), std::invalid_argument);
}

TEST_F(ReadoutsTest, FingerprintBeatsMajorityAndScrambleDoesNot) {
  models::HabitTraining training;
  training.train.epochs = 40;
  const models::HabitModel pooled = models::FitHabitModel(split_->train, {{32}, models::Activation::kTanh, true}, training).model;
  const FingerprintResult r = OperatorFingerprint(pooled, *data_, 0);
  EXPECT_GT(r.accuracy, r.majority);
  EXPECT_LT(r.scramble, r.accuracy);
  EXPECT_LE(r.scramble, r.majority + 0.1);
  const models::HabitModel per_operator = models::FitHabitModel(split_->train, {}, training).model;
  EXPECT_THROW(OperatorFingerprint(per_operator, *data_, 0), std::invalid_argument);
}

TEST_F(ReadoutsTest, LouoPooledOthersBeatASingleOther) {
  models::LouoOptions options;
  options.spec.hidden = {32};
  options.training.train.epochs = 15;
  options.operators = {0, 1};
  const models::LouoResult r = models::LeaveOneUserOut(*data_, options);
  ASSERT_EQ(r.operators.size(), 2u);
  const nlohmann::json j = r.ToJson();
  EXPECT_LT(j["ratios"]["pooled_others"].get<double>(), j["ratios"]["single_other"].get<double>());
}

}  // namespace
}  // namespace hpn::inference
