// The adaptation protocol on arm7 (docs/method.md §3-4): a trained f reads the action, and
// freezing it helps at low N and keeps it clean under corrupted demos.
#include <numeric>

#include <gtest/gtest.h>

#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/model_training.h"
#include "hpn/rng.h"
#include "hpn/split.h"

namespace hpn::models {
namespace {

constexpr int kHeldOutOperator = 3;

class Arm7Adaptation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new Dataset(GenerateArm7(Arm7Options{}, 0));
    const Dataset others =
        Filter(*data_, [](const Episode& e) { return e.operator_id != kHeldOutOperator; });
    DynamicsTraining t;
    t.train.epochs = 15;
    t.train.learning_rate = 2e-3;
    f_star_ = new DynamicsModel(FitDynamicsModel(others, {DynamicsKind::kResidual, {64, 64}}, t).model);
  }
  static void TearDownTestSuite() {
    delete data_;
    delete f_star_;
  }
  static AdaptationResult Run(AdaptationRegime regime, int shots, uint64_t seed, bool ax2) {
    AdaptationSets sets = MakeAdaptationSets(*data_, kHeldOutOperator, shots, seed);
    if (ax2) sets.shots.actions *= 2.0;
    AdaptationOptions options;
    options.regime = regime;
    options.train.seed = seed;
    return Adapt(*f_star_, sets.shots, sets.heldout, options);
  }
  static Dataset* data_;
  static DynamicsModel* f_star_;
};
Dataset* Arm7Adaptation::data_ = nullptr;
DynamicsModel* Arm7Adaptation::f_star_ = nullptr;

// docs/method.md §3: MSE with shuffled actions over MSE with the true ones, on a held-out
// operator the model never saw.
TEST_F(Arm7Adaptation, TrainedPhysicsReadsTheAction) {
  const TransitionTable t =
      Filter(*data_, [](const Episode& e) { return e.operator_id == kHeldOutOperator; }).Flatten();
  std::vector<int64_t> perm(t.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(0);
  Shuffle(perm, rng);
  const TransitionTable shuffled = t.Select(perm);
  const double true_mse = f_star_->MeanSquaredError(t.states, t.actions, t.next_states);
  const double shuffled_mse = f_star_->MeanSquaredError(t.states, shuffled.actions, t.next_states);
  EXPECT_GT(shuffled_mse / true_mse, 10.0) << true_mse << " " << shuffled_mse;
}

TEST_F(Arm7Adaptation, FreezeBeatsScratchAtSixteenShots) {
  double freeze = 0, scratch = 0;
  for (uint64_t seed : {0, 1, 2}) {
    freeze += Run(AdaptationRegime::kFreeze, 16, seed, false).heldout_mse / 3;
    scratch += Run(AdaptationRegime::kScratch, 16, seed, false).heldout_mse / 3;
  }
  EXPECT_LT(freeze, scratch);
}

TEST_F(Arm7Adaptation, FreezeKeepsPhysicsCleanUnderCorruptedDemos) {
  const AdaptationResult freeze = Run(AdaptationRegime::kFreeze, 64, 0, true);
  const AdaptationResult finetune = Run(AdaptationRegime::kFinetune, 64, 0, true);
  EXPECT_LT(10 * freeze.clean_physics_mse, finetune.clean_physics_mse)
      << freeze.clean_physics_mse << " vs " << finetune.clean_physics_mse;
}

TEST_F(Arm7Adaptation, FreezeLeavesThePhysicsBitExact) {
  const AdaptationResult r = Run(AdaptationRegime::kFreeze, 16, 0, true);
  EXPECT_EQ(r.dynamics.network().mlp().parameters(), f_star_->network().mlp().parameters());
  const AdaptationResult t = Run(AdaptationRegime::kFinetune, 16, 0, true);
  EXPECT_NE(t.dynamics.network().mlp().parameters(), f_star_->network().mlp().parameters());
}

// Behaviour cloning never reads f: the same g whatever f is, and f left as it was.
TEST_F(Arm7Adaptation, CloneIgnoresThePhysics) {
  AdaptationSets sets = MakeAdaptationSets(*data_, kHeldOutOperator, 32, 0);
  AdaptationOptions options;
  options.regime = AdaptationRegime::kClone;
  const AdaptationResult a = Adapt(*f_star_, sets.shots, sets.heldout, options);
  DynamicsModel other = *f_star_;
  other.mutable_network().mutable_mlp().mutable_parameters() *= -1.0;
  const AdaptationResult b = Adapt(other, sets.shots, sets.heldout, options);
  EXPECT_EQ(a.interface.mlp().parameters(), b.interface.mlp().parameters());
  EXPECT_EQ(a.dynamics.network().mlp().parameters(), f_star_->network().mlp().parameters());
  // Fitted through f instead, g depends on it.
  options.regime = AdaptationRegime::kFreeze;
  EXPECT_NE(Adapt(*f_star_, sets.shots, sets.heldout, options).interface.mlp().parameters(),
            Adapt(other, sets.shots, sets.heldout, options).interface.mlp().parameters());
}

// The H-step rollout error: at H = 1 it is the one-step error of the same f and g.
TEST_F(Arm7Adaptation, RolloutErrorAtOneStepIsTheOneStepError) {
  const AdaptationResult r = Run(AdaptationRegime::kFreeze, 16, 0, false);
  const AdaptationSets sets = MakeAdaptationSets(*data_, kHeldOutOperator, 16, 0);
  int64_t windows = 0;
  EXPECT_NEAR(InterfaceRolloutMse(r.dynamics, r.interface, sets.heldout, 1, &windows), r.heldout_mse,
              1e-12 * r.heldout_mse);
  EXPECT_EQ(windows, sets.heldout.size());
  const double h5 = InterfaceRolloutMse(r.dynamics, r.interface, sets.heldout, 5, &windows);
  EXPECT_GT(h5, r.heldout_mse);  // errors compound
  EXPECT_LT(windows, sets.heldout.size());  // windows do not cross episode ends
  EXPECT_THROW(InterfaceRolloutMse(r.dynamics, r.interface, sets.heldout, 0), std::domain_error);
}

TEST_F(Arm7Adaptation, SameSeedSameResult) {
  EXPECT_EQ(Run(AdaptationRegime::kFinetune, 16, 4, false).heldout_mse,
            Run(AdaptationRegime::kFinetune, 16, 4, false).heldout_mse);
}

TEST_F(Arm7Adaptation, RefusesBadInput) {
  EXPECT_THROW(MakeAdaptationSets(*data_, 42, 16, 0), std::invalid_argument);
  EXPECT_THROW(MakeAdaptationSets(*data_, 0, 1 << 20, 0), std::invalid_argument);
  AdaptationSets sets = MakeAdaptationSets(*data_, 0, 8, 0);
  TransitionTable empty = sets.shots.Select({});
  EXPECT_THROW(Adapt(*f_star_, empty, sets.heldout, {}), std::invalid_argument);
  sets.shots.actions(0, 0) = std::nan("");
  EXPECT_THROW(Adapt(*f_star_, sets.shots, sets.heldout, {}), std::domain_error);
}

TEST(WithCommandLevel, RecomputesTheRecordedCommands) {
  Arm7Options o;
  o.num_operators = 2;
  o.episodes_per_operator_task = 1;
  const Dataset oracle = GenerateArm7(o, 5);
  const Dataset again = WithCommandLevel(oracle, CommandLevel::kOracle, 0);
  for (size_t i = 0; i < oracle.episodes.size(); ++i) {
    EXPECT_EQ(again.episodes[i].commands, oracle.episodes[i].commands);
  }
  o.command_level = CommandLevel::kCoarse;
  const Dataset coarse = GenerateArm7(o, 5);
  const Dataset recomputed = WithCommandLevel(oracle, CommandLevel::kCoarse, 0);
  EXPECT_EQ(recomputed.metadata.command_level, "coarse");
  for (size_t i = 0; i < coarse.episodes.size(); ++i) {
    EXPECT_LT((recomputed.episodes[i].commands - coarse.episodes[i].commands).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

}  // namespace
}  // namespace hpn::models
