// The joint-primary pixel model on a small rendered arm7 corpus (c redrawn every frame):
// it reads the actions, and shuffled actions move its next-joint error further from
// the clean error than a new nuisance c does; its motion filter; its determinism.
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

TEST_F(PixelModelTest, WrongActionsHurtMoreThanANewNuisance) {
  const double clean = NextJointMse(*model_, *test_, test_->actions);
  // Shuffled actions: the readout of PROTOCOL §6b.
  std::vector<int64_t> perm(test_->size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(1);
  Shuffle(perm, rng);
  Eigen::MatrixXd shuffled(test_->actions.rows(), test_->size());
  for (int64_t i = 0; i < test_->size(); ++i) shuffled.col(i) = test_->actions.col(perm[i]);
  const double wrong_action = NextJointMse(*model_, *test_, shuffled) / clean;
  // The same states rendered under freshly drawn c.
  auto r = ObservationModel::Arm7({.image_size = 32});
  std::vector<uint8_t> frames(test_->frames.size());
  for (int64_t i = 0; i < test_->size(); ++i) {
    const Image o = r->Render(test_->joints.col(i), 0, NuisanceRanges{}.Sample(rng, r->nominal()));
    std::copy(o.rgb.begin(), o.rgb.end(), frames.begin() + i * test_->frame_bytes());
  }
  const double appearance = NextJointMse(*model_, *test_, test_->actions, &frames) / clean;
  // With a probe this coarse (a few hundred frames), the probe's error dominates the
  // next-joint error and the ratio stays modest; the studies measure it at full size.
  EXPECT_GT(wrong_action, 1.25) << "clean " << clean;
  EXPECT_LT(std::abs(std::log(appearance)), std::abs(std::log(wrong_action)))
      << "appearance " << appearance << ", wrong action " << wrong_action;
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
