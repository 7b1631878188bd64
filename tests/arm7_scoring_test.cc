// The reverse-scoring readouts of docs/method.md §2 on the full default arm7 corpus (30,720
// transitions), with f and the habits trained on it: label `long` (make long).
#include <gtest/gtest.h>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"

namespace hpn::inference {
namespace {

// docs/method.md §2 on arm7, seeds 0, 1, 2: the habit prior lifts the mass on the true past,
// the correct prior beats wrong ones, the truth stays feasible, and physics alone is
// already better than chance.
class Arm7ReverseScoring : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Dataset data = models::GenerateArm7(models::Arm7Options{}, 0);
    split_ = new DatasetSplit(Split(data, SplitAxis::kEpisode, 0.25, 0));
    models::DynamicsTraining t;
    t.train.epochs = 30;
    t.train.learning_rate = 2e-3;
    f_ = new models::DynamicsModel(
        models::FitDynamicsModel(split_->train, {models::DynamicsKind::kResidual, {64, 64}}, t).model);
    models::HabitTraining h;
    h.train.epochs = 20;
    g_ = new models::HabitModel(models::FitHabitModel(split_->train, {}, h).model);
  }
  static void TearDownTestSuite() {
    delete split_;
    delete f_;
    delete g_;
  }
  static DatasetSplit* split_;
  static models::DynamicsModel* f_;
  static models::HabitModel* g_;
};
DatasetSplit* Arm7ReverseScoring::split_ = nullptr;
models::DynamicsModel* Arm7ReverseScoring::f_ = nullptr;
models::HabitModel* Arm7ReverseScoring::g_ = nullptr;

TEST_F(Arm7ReverseScoring, HabitPriorLiftsMassAndKeepsTruthFeasible) {
  for (uint64_t seed : {0, 1, 2}) {
    ReverseScoringOptions options;
    options.num_trials = 400;
    options.seed = seed;
    const ReverseScoringResult r = ScoreReverse(*f_, *g_, std::nullopt, split_->test, options);
    EXPECT_GT(r.mass_lift, 0.0) << "seed " << seed;
    EXPECT_GT(r.win_rate, 0.5) << "seed " << seed;
    EXPECT_GE(r.gt_feasible, 0.97) << "seed " << seed;
    EXPECT_GT(r.top1_physics_only, r.top1_chance) << "seed " << seed;
  }
}

TEST_F(Arm7ReverseScoring, OperatorIdentificationBeatsChance) {
  const OperatorIdentification id = IdentifyOperators(*g_, split_->test);
  EXPECT_GT(id.top1, id.chance);
}

}  // namespace
}  // namespace hpn::inference
