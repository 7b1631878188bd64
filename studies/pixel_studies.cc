#include "hpn/studies/pixel_studies.h"

#include <algorithm>
#include <map>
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
enum Stream : uint64_t {
  kWorld = 0, kRender = 1, kSplit = 2, kTraining = 3, kShuffle = 4, kAppearanceCam0 = 5, kOracle = 6, kAppearanceCam1 = 7
};

Eigen::MatrixXd ShuffledColumns(const Eigen::MatrixXd& x, uint64_t seed) {
  std::vector<int64_t> order(x.cols());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  Shuffle(order, rng);
  Eigen::MatrixXd out(x.rows(), x.cols());
  for (int64_t i = 0; i < x.cols(); ++i) out.col(i) = x.col(order[i]);
  return out;
}

// Held-out episodes, about `fraction` of them, drawn so that every (operator, task) pair
// keeps at least one episode in training: the probe then meets no posture family it
// never saw (pairs with a single episode stay in training).
std::vector<int> HeldOutEpisodes(const Dataset& data, double fraction, uint64_t seed) {
  const int n = static_cast<int>(data.episodes.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  Shuffle(order, rng);
  std::map<std::pair<int, int>, int> left_in_training;
  for (const Episode& e : data.episodes) ++left_in_training[{e.operator_id, e.task_id}];
  const int wanted = std::max(1, static_cast<int>(fraction * n + 0.5));
  std::vector<int> held_out;
  for (int e : order) {
    if (static_cast<int>(held_out.size()) == wanted) break;
    int& left = left_in_training[{data.episodes[e].operator_id, data.episodes[e].task_id}];
    if (left < 2) continue;
    --left;
    held_out.push_back(e);
  }
  if (held_out.empty()) {
    hpn::internal::ThrowInvalidArgument("RunPixelNuisanceStudy", "world",
                                        "has one episode per (operator, task): none can be held out with its pair "
                                        "still in training (use episodes_per_operator_task >= 2).");
  }
  std::sort(held_out.begin(), held_out.end());
  return held_out;
}

// Mean over samples of |x_i - y_i|^2.
double MeanSquaredDistance(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  return (x - y).colwise().squaredNorm().mean();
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

  const std::vector<int> test_episodes = HeldOutEpisodes(data, o.test_fraction, DeriveSeed(seed, kSplit));
  std::vector<int> train_episodes;
  for (int e = 0; e < episodes; ++e) {
    if (!std::binary_search(test_episodes.begin(), test_episodes.end(), e)) train_episodes.push_back(e);
  }

  models::PixelTraining training = o.training;
  training.seed = DeriveSeed(seed, kTraining);
  const models::PixelSamples train = models::LoadPixelSamples(data, frames, "cam0", train_episodes);
  const models::PixelModel model = models::TrainPixelModel(train, training, [&](int epoch, double) {
    context.Progress("train pixel model seed " + std::to_string(seed), epoch, training.epochs);
  });
  // The held-out transitions the model's own motion filter would keep.
  const models::PixelSamples all_cam0 = models::LoadPixelSamples(data, frames, "cam0", test_episodes);
  const std::vector<int64_t> moving = models::MovingSamples(all_cam0, model.motion_threshold);
  const models::PixelSamples cam0 = all_cam0.Select(moving);
  const models::PixelSamples cam1 = models::LoadPixelSamples(data, frames, "cam1", test_episodes).Select(moving);

  // do(c): the same states drawn again, each under a fresh c from the corpus's ranges.
  auto r = models::ObservationModel::Arm7(rendering.options);
  std::mt19937_64 appearance0(DeriveSeed(seed, kAppearanceCam0)), appearance1(DeriveSeed(seed, kAppearanceCam1));
  const std::vector<uint8_t> recoloured0 =
      models::RenderUnderDrawnNuisance(*r, cam0.joints, r->CameraIndex("cam0"), rendering.ranges, appearance0);
  const std::vector<uint8_t> recoloured1 =
      models::RenderUnderDrawnNuisance(*r, cam1.joints, r->CameraIndex("cam1"), rendering.ranges, appearance1);
  const Eigen::MatrixXd shuffled = ShuffledColumns(cam0.actions, DeriveSeed(seed, kShuffle));

  // Next-joint predictions under each input, and their errors.
  Eigen::MatrixXd joints, next_clean, next_wrong, next_appearance, next_cam1, next_cam1_appearance, unused;
  model.Predict(cam0, cam0.actions, &joints, &next_clean);
  model.Predict(cam0, shuffled, &unused, &next_wrong);
  model.Predict(cam0, cam0.actions, &unused, &next_appearance, &recoloured0);
  model.Predict(cam1, cam1.actions, &unused, &next_cam1);
  model.Predict(cam1, cam1.actions, &unused, &next_cam1_appearance, &recoloured1);
  const double clean = MeanSquaredDistance(next_clean, cam0.next_joints);
  const double wrong = MeanSquaredDistance(next_wrong, cam0.next_joints);
  const double appearance = MeanSquaredDistance(next_appearance, cam0.next_joints);
  const double second = MeanSquaredDistance(next_cam1, cam1.next_joints);
  const double appearance_second = MeanSquaredDistance(next_cam1_appearance, cam1.next_joints);

  // The proprioceptive oracle: joint-space f on the same training episodes.
  Dataset train_data;
  train_data.metadata = data.metadata;
  for (int e : train_episodes) train_data.episodes.push_back(data.episodes[e]);
  models::DynamicsTraining dynamics;
  dynamics.train.seed = DeriveSeed(seed, kOracle);
  const models::DynamicsFit oracle = models::FitDynamicsModel(train_data, models::DynamicsSpec{}, dynamics);
  const double oracle_mse = MeanSquaredDistance(oracle.model.PredictBatch(cam0.joints, cam0.actions), cam0.next_joints);

  return {{"ratios",
           {{"wrong_action", wrong / clean},
            {"appearance", appearance / clean},
            {"second_camera", second / clean},
            {"appearance_second_camera", appearance_second / second}}},
          // How far the prediction itself moves, paired per transition, over the clean error:
          // ~0 for a model that ignores c, whatever c the held-out frames had.
          {"sensitivity",
           {{"wrong_action", MeanSquaredDistance(next_wrong, next_clean) / clean},
            {"appearance", MeanSquaredDistance(next_appearance, next_clean) / clean},
            {"appearance_second_camera", MeanSquaredDistance(next_cam1_appearance, next_cam1) / second}}},
          {"next_joint_mse",
           {{"clean", clean}, {"wrong_action", wrong}, {"appearance", appearance}, {"second_camera", second},
            {"appearance_second_camera", appearance_second}, {"oracle", oracle_mse}}},
          {"probe_mse", MeanSquaredDistance(joints, cam0.joints)},
          {"train_samples", model.num_train_samples},
          {"test_samples", cam0.size()},
          {"test_episodes", static_cast<int64_t>(test_episodes.size())},
          {"motion_threshold", model.motion_threshold},
          {"final_train_loss", model.train_loss.back()}};
}

}  // namespace

PixelStudyOptions::PixelStudyOptions() {
  // Two episodes per (operator, task), so a held-out episode's pair stays in training
  // (HeldOutEpisodes): with one, the probe meets unseen postures and its error swamps the
  // action's effect (seed 0, before the split kept pairs: wrong-action ratio 1.23 with
  // one episode, 1.99 with two).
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
