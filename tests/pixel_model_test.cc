// The joint-primary pixel model on a small rendered arm7 corpus (c redrawn every frame):
// it reads the actions; its motion filter; its determinism.
#include <gtest/gtest.h>

#include <random>

#include "hpn/models/arm7_world.h"
#include "hpn/models/observation_model.h"
#include "hpn/models/pixel_model.h"
#include "hpn/models/rendered_observations.h"
#include "hpn/rng.h"
#include "test_util.h"

namespace hpn::models {
namespace {

class PixelModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Arm7Options o;
    o.num_operators = 2;
    o.num_tasks = 2;
    o.episodes_per_operator_task = 2;
    o.steps_per_episode = 40;
    data_ = new Dataset(GenerateArm7(o, 5));
    dir_ = new testing::TempDir;
    RenderConfig config;
    config.options.image_size = 32;
    config.seed = 5;
    config.redraw_every_frame = true;
    WriteRenderedDataset(*data_, *dir_ / "px.h5", config);
    const ObservationReader frames(*dir_ / "px.h5");
    // Interleaved steps, not whole episodes: a corpus this small cannot teach Enc the
    // postures of an unseen episode (the studies hold out whole episodes of a larger one).
    const PixelSamples all = LoadPixelSamples(*data_, frames, "cam0", {0, 1, 2, 3, 4, 5, 6, 7});
    std::vector<int64_t> train, test;
    for (int64_t i = 0; i < all.size(); ++i) (all.steps[i] % 4 == 1 ? test : train).push_back(i);
    train_ = new PixelSamples(all.Select(train));
    test_ = new PixelSamples(all.Select(test));
    PixelTraining training;
    training.epochs = 150;
    training.batch_size = 32;
    training.network.channels = {8, 16, 16};
    training.network.latent = 32;
    model_ = new PixelModel(TrainPixelModel(*train_, training));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete test_;
    delete train_;
    delete dir_;
    delete data_;
  }

  static Dataset* data_;
  static testing::TempDir* dir_;
  static PixelSamples *train_, *test_;
  static PixelModel* model_;
};

Dataset* PixelModelTest::data_ = nullptr;
testing::TempDir* PixelModelTest::dir_ = nullptr;
PixelSamples* PixelModelTest::train_ = nullptr;
PixelSamples* PixelModelTest::test_ = nullptr;
PixelModel* PixelModelTest::model_ = nullptr;

TEST_F(PixelModelTest, ShuffledActionsRaiseTheErrorAndMoveThePrediction) {
  const double clean = NextJointMse(*model_, *test_, test_->actions);
  std::vector<int64_t> perm(test_->size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(1);
  Shuffle(perm, rng);
  Eigen::MatrixXd shuffled(test_->actions.rows(), test_->size());
  for (int64_t i = 0; i < test_->size(); ++i) shuffled.col(i) = test_->actions.col(perm[i]);
  Eigen::MatrixXd unused, next_clean, next_wrong;
  model_->Predict(*test_, test_->actions, &unused, &next_clean);
  model_->Predict(*test_, shuffled, &unused, &next_wrong);
  // With a probe this coarse (a few hundred frames), the probe's error dominates the
  // next-joint error and the ratio stays modest; the studies measure it at full size
  // (and whether a new c moves the prediction less: the pixel_nuisance notebook's test;
  // at this size it moves it about as much).
  EXPECT_GT(NextJointMse(*model_, *test_, shuffled) / clean, 1.25) << "clean " << clean;
  EXPECT_GT((next_wrong - next_clean).colwise().squaredNorm().mean(), 0.1 * clean);
}

// do(c) draws the same states again under other c: other pixels, one frame per state.
TEST_F(PixelModelTest, DoCRendersTheSameStatesUnderAnotherC) {
  auto r = ObservationModel::Arm7({.image_size = 32});
  std::mt19937_64 rng(2);
  const std::vector<uint8_t> frames = RenderUnderDrawnNuisance(*r, test_->joints.leftCols(3), 0, NuisanceRanges{}, rng);
  ASSERT_EQ(frames.size(), 3 * test_->frame_bytes());
  EXPECT_FALSE(std::equal(frames.begin(), frames.end(), test_->frames.begin()));
}

TEST(PixelSamples, MotionFilterNeverKeepsIdleTransitions) {
  PixelSamples s;
  s.image_size = 8;
  s.joints = Eigen::MatrixXd::Zero(2, 5);
  s.next_joints = s.joints;
  s.next_joints(0, 3) = 0.1;  // one moving transition among four idle ones
  s.actions = Eigen::MatrixXd::Zero(1, 5);
  s.frames.assign(5 * s.frame_bytes(), 0);
  s.episodes.assign(5, 0);
  s.steps = {0, 1, 2, 3, 4};
  EXPECT_EQ(MotionThreshold(s, 0.5), 0.0);
  EXPECT_EQ(MovingSamples(s, 0.0), std::vector<int64_t>{3});
  EXPECT_THROW(s.Select({5}), std::invalid_argument);
}

TEST_F(PixelModelTest, TheMotionFilterKeepsTheMovingHalfAndTheLossFalls) {
  EXPECT_LE(model_->num_train_samples, train_->size() / 2 + 2);
  EXPECT_GE(model_->num_train_samples, train_->size() / 2 - 2);
  ASSERT_EQ(model_->train_loss.size(), 150u);
  EXPECT_LT(model_->train_loss.back(), 0.5 * model_->train_loss.front());
}

TEST_F(PixelModelTest, SameSeedSameModel) {
  PixelTraining training = model_->training;
  training.epochs = 2;
  const PixelModel a = TrainPixelModel(*train_, training), b = TrainPixelModel(*train_, training);
  for (int p = 0; p < kNumPixelParts; ++p) {
    EXPECT_EQ(a.network.parameters(static_cast<PixelPart>(p)), b.network.parameters(static_cast<PixelPart>(p)));
  }
}

}  // namespace
}  // namespace hpn::models
