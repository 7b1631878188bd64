#include "hpn/studies/pixel_studies.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/models/model_training.h"
#include "hpn/models/observation_model.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

namespace {

// Streams of DeriveSeed(pipeline seed, stream).
enum Stream : uint64_t { kWorld = 0, kRender = 1, kSplit = 2, kTraining = 3, kShuffle = 4, kAppearance = 5, kOracle = 6 };

// The same states rendered again, each under a freshly drawn c: do(c).
std::vector<uint8_t> RenderUnderNewNuisance(const models::PixelSamples& samples, const models::RenderConfig& rendering,
                                            const std::string& camera, uint64_t seed) {
  auto r = models::ObservationModel::Arm7(rendering.options);
  const int cam = r->CameraIndex(camera);
  std::mt19937_64 rng(seed);
  std::vector<uint8_t> frames(samples.frames.size());
  for (int64_t i = 0; i < samples.size(); ++i) {
    const models::Image o = r->Render(samples.joints.col(i), cam, rendering.ranges.Sample(rng, r->nominal()));
    std::copy(o.rgb.begin(), o.rgb.end(), frames.begin() + i * samples.frame_bytes());
  }
  return frames;
}

Eigen::MatrixXd ShuffledColumns(const Eigen::MatrixXd& x, uint64_t seed) {
  std::vector<int64_t> order(x.cols());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  Shuffle(order, rng);
  Eigen::MatrixXd out(x.rows(), x.cols());
  for (int64_t i = 0; i < x.cols(); ++i) out.col(i) = x.col(order[i]);
  return out;
}

// Only the held-out transitions the model's motion filter would keep.
std::vector<int64_t> Moving(const models::PixelSamples& s, double threshold) {
  std::vector<int64_t> kept;
  for (int64_t i = 0; i < s.size(); ++i) {
    if ((s.next_joints.col(i) - s.joints.col(i)).norm() >= threshold) kept.push_back(i);
  }
  return kept;
}

nlohmann::json OneRun(const PixelStudyOptions& o, uint64_t seed, const std::filesystem::path& folder,
                      const StudyContext& context) {
  const Dataset data = models::GenerateArm7(o.world, DeriveSeed(seed, kWorld));
  models::RenderConfig rendering = o.rendering;
  rendering.seed = DeriveSeed(seed, kRender);
  const std::filesystem::path corpus = folder / ("pixels_seed" + std::to_string(seed) + ".h5");
  const int episodes = static_cast<int>(data.episodes.size());
  models::WriteRenderedDataset(data, corpus, rendering,
                               [&](int done) { context.Progress("render seed " + std::to_string(seed), done, episodes); });
  const ObservationReader frames(corpus);

  std::vector<int> order(episodes);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 split_rng(DeriveSeed(seed, kSplit));
  Shuffle(order, split_rng);
  const int num_test = std::max(1, static_cast<int>(o.test_fraction * episodes + 0.5));
  std::vector<int> test_episodes(order.begin(), order.begin() + num_test), train_episodes(order.begin() + num_test, order.end());
  std::sort(test_episodes.begin(), test_episodes.end());
  std::sort(train_episodes.begin(), train_episodes.end());

  models::PixelTraining training = o.training;
  training.seed = DeriveSeed(seed, kTraining);
  const models::PixelSamples train = models::LoadPixelSamples(data, frames, "cam0", train_episodes);
  const models::PixelModel model = models::TrainPixelModel(train, training, [&](int epoch, double) {
    context.Progress("train pixel model seed " + std::to_string(seed), epoch, training.epochs);
  });
  // The motion threshold the model was trained with, applied to the held-out transitions.
  const models::PixelSamples all_cam0 = models::LoadPixelSamples(data, frames, "cam0", test_episodes);
  const std::vector<int64_t> moving = Moving(all_cam0, model.motion_threshold);
  const models::PixelSamples cam0 = all_cam0.Select(moving);
  const models::PixelSamples cam1 = models::LoadPixelSamples(data, frames, "cam1", test_episodes).Select(moving);

  const double clean = models::NextJointMse(model, cam0, cam0.actions);
  const double wrong = models::NextJointMse(model, cam0, ShuffledColumns(cam0.actions, DeriveSeed(seed, kShuffle)));
  const std::vector<uint8_t> recoloured0 = RenderUnderNewNuisance(cam0, rendering, "cam0", DeriveSeed(seed, kAppearance));
  const std::vector<uint8_t> recoloured1 = RenderUnderNewNuisance(cam1, rendering, "cam1", DeriveSeed(seed, kAppearance) + 1);
  const double appearance = models::NextJointMse(model, cam0, cam0.actions, &recoloured0);
  const double second = models::NextJointMse(model, cam1, cam1.actions);
  const double appearance_second = models::NextJointMse(model, cam1, cam1.actions, &recoloured1);
  Eigen::MatrixXd joints, next_joints;
  model.Predict(cam0, cam0.actions, &joints, &next_joints);
  const double probe = (joints - cam0.joints).colwise().squaredNorm().mean();

  // The proprioceptive oracle: joint-space f on the same training episodes.
  Dataset train_data;
  train_data.metadata = data.metadata;
  for (int e : train_episodes) train_data.episodes.push_back(data.episodes[e]);
  models::DynamicsTraining dynamics;
  dynamics.train.seed = DeriveSeed(seed, kOracle);
  const models::DynamicsFit oracle = models::FitDynamicsModel(train_data, models::DynamicsSpec{}, dynamics);
  const double oracle_mse = (oracle.model.PredictBatch(cam0.joints, cam0.actions) - cam0.next_joints).colwise().squaredNorm().mean();

  return {{"ratios",
           {{"wrong_action", wrong / clean},
            {"appearance", appearance / clean},
            {"second_camera", second / clean},
            {"appearance_second_camera", appearance_second / second}}},
          {"next_joint_mse",
           {{"clean", clean}, {"wrong_action", wrong}, {"appearance", appearance}, {"second_camera", second},
            {"appearance_second_camera", appearance_second}, {"oracle", oracle_mse}}},
          {"probe_mse", probe},
          {"train_samples", model.num_train_samples},
          {"test_samples", cam0.size()},
          {"test_episodes", num_test},
          {"motion_threshold", model.motion_threshold},
          {"final_train_loss", model.train_loss.back()}};
}

}  // namespace

PixelStudyOptions::PixelStudyOptions() {
  // Two episodes per (operator, task): a held-out episode's pair is in training. With
  // one, the probe meets unseen postures and its error swamps the action's effect
  // (seed 0: wrong-action ratio 1.23 with one, 1.99 with two).
  world.episodes_per_operator_task = 2;
  rendering.redraw_every_frame = true;
}

PixelStudyOptions PixelStudyOptions::Quick() {
  PixelStudyOptions o;
  o.world.num_operators = 4;
  o.world.num_tasks = 2;
  o.world.episodes_per_operator_task = 2;
  o.world.steps_per_episode = 60;
  o.rendering.options.image_size = 32;
  o.training.network.channels = {8, 16, 16};
  o.training.network.latent = 32;
  o.training.epochs = 40;
  o.training.batch_size = 32;
  return o;
}

void PixelStudyOptions::Validate() const {
  world.Validate();
  rendering.Validate();
  training.Validate();
  hpn::internal::CheckInRange("PixelStudyOptions", "test_fraction", test_fraction, 0.05, 0.5);
  CheckSeeds(seeds);
  for (const char* camera : {"cam0", "cam1"}) {
    if (std::find(rendering.cameras.begin(), rendering.cameras.end(), camera) == rendering.cameras.end()) {
      hpn::internal::ThrowInvalidArgument("PixelStudyOptions", "rendering.cameras",
                                     std::string("must include ") + camera + " (trained on cam0, cam1 held out).");
    }
  }
}

nlohmann::json PixelStudyOptions::ToJson() const {
  nlohmann::json render = rendering.ToJson();
  render.erase("seed");  // drawn per pipeline seed
  nlohmann::json train = training.ToJson();
  train.erase("seed");
  return {{"world",
           {{"name", "arm7"},
            {"num_operators", world.num_operators},
            {"num_tasks", world.num_tasks},
            {"episodes_per_operator_task", world.episodes_per_operator_task},
            {"steps_per_episode", world.steps_per_episode}}},
          {"rendering", render},
          {"training", train},
          {"test_fraction", test_fraction},
          {"evaluated", "held-out transitions at or above the model's motion threshold"},
          {"oracle", "residual MLP f(z, a) 256-256 tanh, hpn train dynamics defaults"}};
}

nlohmann::json RunPixelNuisanceStudy(const PixelStudyOptions& options, const StudyContext& context) {
  options.Validate();
  std::filesystem::path folder = options.work_dir;
  bool temporary = false;
  if (folder.empty()) {
    folder = std::filesystem::temp_directory_path() / ("hpn_pixels_" + std::to_string(std::random_device{}()));
    temporary = true;
  }
  std::filesystem::create_directories(folder);
  nlohmann::json report;
  try {
    report = RepeatOverSeeds(options.seeds, SeedScope::kPipeline,
                             [&](uint64_t seed) { return OneRun(options, seed, folder, context); });
  } catch (...) {
    if (temporary) std::filesystem::remove_all(folder);
    throw;
  }
  if (temporary) std::filesystem::remove_all(folder);
  StampReport(report, "pixel_nuisance", context.command, options.ToJson());
  return report;
}

}  // namespace hpn::studies
