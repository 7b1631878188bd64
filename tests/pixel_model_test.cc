// The joint-primary pixel model on a small rendered arm7 corpus (c redrawn every frame):
// it reads the actions; its motion filter; its determinism; its multistep unroll and
// low-shot adaptation; and the two latent baselines beside it.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <numeric>
#include <random>

#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/pixel_baselines.h"
#include "hpn/models/pixels/pixel_model.h"
#include "hpn/models/pixels/pixel_model_io.h"
#include "hpn/report.h"
#include "hpn/error.h"
#include "hpn/models/pixels/rendered_observations.h"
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
    WriteRenderedDataset(*data_, *ObservationModel::Arm7(config.options), *dir_ / "px.h5", config);
    const ObservationReader frames(*dir_ / "px.h5");
    // Interleaved steps, not whole episodes: a corpus this small cannot teach Enc the
    // postures of an unseen episode (the studies hold out whole episodes of a larger one).
    const PixelSamples all = LoadPixelSamples(*data_, frames, "cam0", {0, 1, 2, 3, 4, 5, 6, 7}, 7, /*next_frames=*/true);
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

// The appearance-consistency term: refused without o~; with o~ = o it adds nothing (the
// same model, bit for bit: both encoder passes add zero gradients); with o~ the same
// states under other c it moves less of Enc's variation with c on held-out states.
TEST_F(PixelModelTest, TheAppearanceTermPullsEncOfOneStateUnderTwoCTogether) {
  PixelTraining training = model_->training;
  training.epochs = 40;
  training.appearance_weight = 1.0;
  PixelSamples with = *train_;
  EXPECT_THROW(TrainPixelModel(with, training), std::invalid_argument);
  with.appearance_frames = with.frames;
  const PixelModel unchanged = TrainPixelModel(with, training);
  training.appearance_weight = 0.0;
  const PixelModel off = TrainPixelModel(*train_, training);
  for (int p = 0; p < kNumPixelParts; ++p) {
    EXPECT_EQ(unchanged.network.parameters(static_cast<PixelPart>(p)), off.network.parameters(static_cast<PixelPart>(p)));
  }

  auto r = ObservationModel::Arm7({.image_size = 32});
  std::mt19937_64 rng(3);
  with.appearance_frames = RenderUnderDrawnNuisance(*r, with.joints, 0, NuisanceRanges{}, rng);
  training.appearance_weight = 1.0;
  const PixelModel pulled = TrainPixelModel(with, training);
  const std::vector<uint8_t> recoloured = RenderUnderDrawnNuisance(*r, test_->joints, 0, NuisanceRanges{}, rng);
  // The share of Enc's spread over the held-out frames that a new c moves.
  const auto share = [&](const PixelModel& m) {
    const Eigen::MatrixXd z = m.Encode(*test_), z_new = m.Encode(*test_, &recoloured);
    return (z_new - z).colwise().squaredNorm().mean() / (z.colwise() - z.rowwise().mean()).colwise().squaredNorm().mean();
  };
  EXPECT_LT(share(pulled), 0.8 * share(off));
}

// A model file: the loaded model predicts bit for bit what the saved one did and keeps
// its training (adaptation starts from it); a part of the wrong length, a foreign file
// and a non-finite weight are refused, naming the field.
TEST_F(PixelModelTest, AModelFileLoadsTheSamePredictions) {
  const std::filesystem::path path = *dir_ / "pixel_model.json";
  SavePixelModel(*model_, {{"note", "test"}}, path);
  const PixelModel loaded = LoadPixelModel(path);
  Eigen::MatrixXd j0, n0, j1, n1;
  model_->Predict(*test_, test_->actions, &j0, &n0);
  loaded.Predict(*test_, test_->actions, &j1, &n1);
  EXPECT_EQ(j0, j1);
  EXPECT_EQ(n0, n1);
  EXPECT_EQ(loaded.training.ToJson(), model_->training.ToJson());
  EXPECT_EQ(loaded.motion_threshold, model_->motion_threshold);
  EXPECT_EQ(loaded.train_loss, model_->train_loss);

  std::ifstream in(path);
  const nlohmann::json saved = nlohmann::json::parse(in);
  const auto refused = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
    nlohmann::json j = saved;
    edit(j);
    WriteJsonReport(j, *dir_ / "edited.json");
    try {
      LoadPixelModel(*dir_ / "edited.json");
      ADD_FAILURE() << field << ": accepted";
    } catch (const DatasetError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused([](nlohmann::json& j) { j["parts"]["fc"].erase(0); }, "parts.fc");
  refused([](nlohmann::json& j) { j["parts"]["delta"][3] = 1e300; }, "parts.delta[3]");
  refused([](nlohmann::json& j) { j["spec"]["channels"] = {8, 16}; }, "spec.channels");
  refused([](nlohmann::json& j) { j["joint_scale"][0] = 0.0; }, "joint_scale[0]");
  refused([](nlohmann::json& j) { j["hpn_model"] = "dynamics"; }, "hpn_model");
  refused([](nlohmann::json& j) { j["pixel_training"]["learning_rate"] = -1.0; }, "pixel_training.learning_rate");
  refused([](nlohmann::json& j) { j["pixel_training"]["seed"] = -3; }, "pixel_training.seed");

  // Seeds span uint64 (DeriveSeed's are above 2^63 half the time).
  PixelModel big_seed = *model_;
  big_seed.training.seed = 0xfedcba9876543210ull;
  SavePixelModel(big_seed, {}, path);
  EXPECT_EQ(LoadPixelModel(path).training.seed, 0xfedcba9876543210ull);
}

// The loader checks a file's part lengths against part_sizes before it builds the
// network: they must be the network's own, for odd sizes and widths too.
TEST(PixelNetworkSpec, PartSizesAreTheNetworksOwn) {
  for (const int size : {8, 9, 33, 64}) {
    PixelNetworkSpec spec;
    spec.image_size = size;
    spec.channels = {3, 5, 7};
    spec.latent = 11;
    spec.probe_hidden = 4;
    spec.delta_hidden = 6;
    spec.joints = 5;
    spec.actions = 2;
    std::mt19937_64 rng(0);
    const PixelNetwork net(spec, rng);
    for (int p = 0; p < kNumPixelParts; ++p) {
      EXPECT_EQ(spec.part_sizes()[p], net.parameters(static_cast<PixelPart>(p)).size()) << "size " << size << " part " << p;
    }
  }
}

// H = 1 is the one-step prediction; beyond it delta is unrolled with Enc(o_t) fixed, so
// repeating one action adds the same delta(z, a) at every step.
TEST_F(PixelModelTest, PredictAfterUnrollsDeltaFromAFixedEncoding) {
  Eigen::MatrixXd joints, next;
  model_->Predict(*test_, test_->actions, &joints, &next);
  const Eigen::MatrixXd one = model_->PredictAfter(*test_, {test_->actions});
  const Eigen::MatrixXd two = model_->PredictAfter(*test_, {test_->actions, test_->actions});
  EXPECT_LT((one - next).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(((two - one) - (one - joints)).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT((two - one).cwiseAbs().maxCoeff(), 1e-4);  // delta is not zero
  EXPECT_THROW(model_->PredictAfter(*test_, {}), std::invalid_argument);
  EXPECT_THROW(model_->PredictAfter(*test_, {test_->actions.leftCols(3)}), std::invalid_argument);
}

std::vector<int64_t> FirstIndices(int64_t n) {
  std::vector<int64_t> out(n);
  std::iota(out.begin(), out.end(), 0);
  return out;
}

// freeze holds Enc and probe and moves delta; finetune moves Enc too; scratch starts
// afresh from the shots' own standardisation.
TEST_F(PixelModelTest, AdaptationRegimesMoveOnlyWhatTheySay) {
  const PixelSamples shots = test_->Select(FirstIndices(24));
  PixelAdaptation adaptation;
  adaptation.steps = 20;
  adaptation.batch_size = 8;
  adaptation.regime = AdaptationRegime::kFreeze;
  const PixelModel frozen = AdaptPixelModel(*model_, shots, adaptation);
  for (const PixelPart part : {PixelPart::kConv1, PixelPart::kConv2, PixelPart::kConv3, PixelPart::kFc, PixelPart::kProbe}) {
    EXPECT_EQ(frozen.network.parameters(part), model_->network.parameters(part));
  }
  EXPECT_NE(frozen.network.parameters(PixelPart::kDelta), model_->network.parameters(PixelPart::kDelta));
  EXPECT_EQ(frozen.joint_mean, model_->joint_mean);
  EXPECT_EQ(frozen.num_train_samples, 24);
  adaptation.regime = AdaptationRegime::kFinetune;
  const PixelModel finetuned = AdaptPixelModel(*model_, shots, adaptation);
  EXPECT_NE(finetuned.network.parameters(PixelPart::kConv1), model_->network.parameters(PixelPart::kConv1));
  EXPECT_NE(finetuned.network.parameters(PixelPart::kProbe), model_->network.parameters(PixelPart::kProbe));
  EXPECT_EQ(finetuned.joint_mean, model_->joint_mean);
  EXPECT_EQ(finetuned.action_scale, model_->action_scale);
  // Exactly the steps asked for: 24 shots in batches of 8 are 3 steps an epoch, so 20
  // steps end a third of the way into the seventh epoch.
  EXPECT_EQ(finetuned.train_loss.size(), 7u);
  adaptation.regime = AdaptationRegime::kScratch;
  const PixelModel scratch = AdaptPixelModel(*model_, shots, adaptation);
  EXPECT_NE(scratch.joint_mean, model_->joint_mean);
  EXPECT_EQ(scratch.num_train_samples, 24);  // every shot that moves at all: here, all of them
  // Freeze's few steps on delta alone keep the pretrained model's quality; scratch on 24
  // transitions cannot read joints from pixels yet.
  EXPECT_LT(NextJointMse(frozen, *test_, test_->actions), NextJointMse(scratch, *test_, test_->actions));
  adaptation.regime = AdaptationRegime::kClone;
  EXPECT_THROW(AdaptPixelModel(*model_, shots, adaptation), std::invalid_argument);
  adaptation.regime = AdaptationRegime::kFreeze;
  EXPECT_THROW(AdaptPixelModel(*model_, test_->Select({0}), adaptation), std::invalid_argument);
}

PixelBaselineTraining SmallBaseline(PixelBaseline kind, int epochs) {
  PixelBaselineTraining t;
  t.kind = kind;
  t.network.channels = {8, 16, 16};
  t.network.latent = 32;
  t.epochs = epochs;
  t.batch_size = 32;
  t.probe_epochs = 50;
  return t;
}

// The entangled baseline's Enc is its random initialisation, untouched; the latent-only
// objective, with nothing to anchor Enc, shrinks the latent it starts from (the same
// initial Enc: same seed, same shape). Shrinking alone is not collapse (a rescaled latent
// keeps its information); whether the action still matters is the studies' readout.
TEST_F(PixelModelTest, LatentOnlyShrinksItsLatentWhileTheEntangledEncoderStaysFrozen) {
  const PixelBaselineModel entangled = TrainPixelBaseline(*train_, SmallBaseline(PixelBaseline::kEntangled, 20));
  const PixelBaselineModel entangled_longer = TrainPixelBaseline(*train_, SmallBaseline(PixelBaseline::kEntangled, 40));
  for (int p = 0; p < 4; ++p) {
    const auto part = static_cast<PixelPart>(p);
    EXPECT_EQ(entangled.encoder.parameters(part), entangled_longer.encoder.parameters(part));
  }
  EXPECT_NE(entangled.transition.parameters(), entangled_longer.transition.parameters());
  const PixelBaselineModel latent_only = TrainPixelBaseline(*train_, SmallBaseline(PixelBaseline::kLatentOnly, 150));
  // Measured: 0.0196 at initialisation, 0.0148 after 40 epochs, 0.0115 after 150.
  EXPECT_GT(entangled.latent_effective_dims, 1.0);  // a random encoder spreads its frames over several dimensions
  EXPECT_LT(latent_only.latent_spread, 0.8 * latent_only.initial_latent_spread)
      << "latent_only " << latent_only.latent_spread << ", initial " << latent_only.initial_latent_spread;
  EXPECT_LT(latent_only.train_loss.back(), latent_only.train_loss.front());
  const Eigen::MatrixXd next = entangled.PredictAfter(*test_, {test_->actions});
  ASSERT_EQ(next.rows(), 7);
  ASSERT_EQ(next.cols(), test_->size());
  EXPECT_TRUE(next.allFinite());
  EXPECT_EQ(entangled.PredictLatentAfter(*test_, {test_->actions, test_->actions}).rows(), 32);
}

TEST_F(PixelModelTest, BaselinesNeedTheNextFrames) {
  PixelSamples without = *train_;
  without.next_frames.clear();
  EXPECT_THROW(TrainPixelBaseline(without, SmallBaseline(PixelBaseline::kEntangled, 1)), std::invalid_argument);
  EXPECT_EQ(ParsePixelBaseline("latent_only"), PixelBaseline::kLatentOnly);
  EXPECT_THROW(ParsePixelBaseline("pixels"), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::models
