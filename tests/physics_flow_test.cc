#include <numeric>

#include <gtest/gtest.h>

#include "hpn/error.h"
#include "hpn/models/flows/flow_sampling.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/models/flows/physics_flow.h"
#include "hpn/split.h"
#include "test_util.h"

namespace hpn::models {
namespace {

class PhysicsFlowTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    split_ = new DatasetSplit(Split(testing::SmallArm7Dataset(5), SplitAxis::kEpisode, 0.25, 1));
    PhysicsFlowOptions options;
    options.hidden = {64, 64};
    options.training.iterations = 2000;
    flow_ = new FlowModel(FitPhysicsFlow(split_->train.Flatten(), options));
  }
  static void TearDownTestSuite() {
    delete flow_;
    delete split_;
  }
  static DatasetSplit* split_;
  static FlowModel* flow_;
};
DatasetSplit* PhysicsFlowTest::split_ = nullptr;
FlowModel* PhysicsFlowTest::flow_ = nullptr;

// docs/method.md §5 (b): the physics flow needs the actions; shuffling them raises its loss.
TEST_F(PhysicsFlowTest, ShuffledActionsRaiseTheCfmLoss) {
  const CfmShuffle r = CfmShuffleRatio(*flow_, split_->test.Flatten(), 0.01, 0);
  EXPECT_GT(r.ratio, 5.0) << r.loss_true << " vs " << r.loss_shuffled;
}

// The density of the observed next state under the true action beats the density under
// another transition's action, for most transitions.
TEST_F(PhysicsFlowTest, DensityPrefersTheTrueAction) {
  const TransitionTable test = split_->test.Flatten();
  const int64_t n = std::min<int64_t>(test.size(), 60);
  TransitionTable part = test.Select([&] {
    std::vector<int64_t> columns(n);
    std::iota(columns.begin(), columns.end(), 0);
    return columns;
  }());
  TransitionTable swapped = part;
  for (int64_t i = 0; i < n; ++i) swapped.actions.col(i) = part.actions.col((i + n / 2) % n);
  const auto physics = models::MakeFlowPhysicsLikelihood(*flow_, {});
  const Eigen::VectorXd truth = physics(part.states, part.actions, part.next_states);
  const Eigen::VectorXd other = physics(swapped.states, swapped.actions, swapped.next_states);
  EXPECT_TRUE(truth.allFinite());
  EXPECT_GT((truth.array() > other.array()).cast<double>().mean(), 0.9);
}

// The flow as the reverse scorer's physics factor ranks the true past far above chance,
// and it is the flow that ranks: the same trials scored through f's own factor give
// other masses.
TEST_F(PhysicsFlowTest, RanksCandidatePastsAsThePhysicsFactor) {
  DynamicsTraining f_training;
  f_training.train.epochs = 30;
  HabitTraining g_training;
  g_training.train.epochs = 30;
  const DynamicsModel f = FitDynamicsModel(split_->train, {DynamicsKind::kResidual, {32}}, f_training).model;
  const HabitModel g = FitHabitModel(split_->train, {}, g_training).model;
  inference::ReverseScoringOptions options;
  options.num_trials = 60;
  options.candidates.num_candidates = 8;
  options.candidates.generators = {inference::CandidateGenerator::kDataset, inference::CandidateGenerator::kShuffled};
  const inference::ReverseScoringResult through_f = inference::ScoreReverse(f, g, std::nullopt, split_->test, options);
  options.physics = models::MakeFlowPhysicsLikelihood(*flow_, {});
  const inference::ReverseScoringResult r = inference::ScoreReverse(f, g, std::nullopt, split_->test, options);
  EXPECT_GT(r.top1_physics_only, 3.0 / 8.0);
  EXPECT_GT(r.mass_gt_physics_only, 3.0 / 8.0);
  EXPECT_NE(r.mass_gt_physics_only, through_f.mass_gt_physics_only);
}

TEST_F(PhysicsFlowTest, SavedFlowLoadsBitForBit) {
  testing::TempDir dir;
  SaveFlowModel(*flow_, {{"note", "test"}}, dir / "flow.json");
  const FlowModel loaded = LoadFlowModel(dir / "flow.json");
  EXPECT_EQ(loaded.field.network().parameters(), flow_->field.network().parameters());
  EXPECT_EQ(loaded.state.scale, flow_->state.scale);
  EXPECT_EQ(loaded.condition.mean, flow_->condition.mean);
  EXPECT_EQ(LoadModelTraining(dir / "flow.json")["note"], "test");
  std::string text = testing::ReadBytes(dir / "flow.json");
  text.replace(text.find("\"parameters\""), 12, "\"parameterz\"");
  testing::WriteBytes(dir / "bad.json", text);
  try {
    LoadFlowModel(dir / "bad.json");
    FAIL() << "a flow without parameters loaded";
  } catch (const hpn::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("parameters"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadDynamicsModel(dir / "flow.json"), hpn::DatasetError);
}

}  // namespace
}  // namespace hpn::models
