// hpn pixel train --data D --out M: the joint-primary pixel model on a rendered dataset's
// frames (hpn generate --render), written as a model file (hpn/models/pixels/pixel_model_io.h).
// hpn pixel eval --model M --data D --out R: its next-joint error there, with true and
// shuffled actions (and, with --appearance, under a redrawn c).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <numeric>
#include <random>

#include "flags.h"
#include "hpn/dataset_io.h"
#include "hpn/internal/check.h"
#include "hpn/models/pixels/pixel_model_io.h"
#include "hpn/models/pixels/rendered_observations.h"
#include "hpn/observations.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/worlds/world_registry.h"
#include "model_flags.h"
#include "pixel_commands.h"

namespace hpn::cli {

namespace {

// The rendered dataset at `path`: its transitions, and a reader for its frames.
struct PixelData {
  Dataset data;
  std::unique_ptr<ObservationReader> frames;
};

PixelData ReadPixelData(const Flags& flags, const std::string& flag, const std::string& path) {
  PixelData d;
  d.data = ReadDatasetFlag(flags, flag, path);
  if (d.data.metadata.observations.empty()) {
    flags.Fail("--" + flag + " " + path + " has no frames; write one with hpn generate --render cam0,cam1");
  }
  d.frames = flags.Load(flag, [&] { return std::make_unique<ObservationReader>(path); });
  return d;
}

// The transitions of `episodes` (--episodes, default all) from `camera`.
models::PixelSamples LoadSamples(const Flags& flags, const PixelData& d, const std::string& camera, int joints,
                                 const std::string& episodes_text) {
  const std::vector<std::string>& cameras = d.data.metadata.observations.cameras;
  if (std::find(cameras.begin(), cameras.end(), camera) == cameras.end()) {
    std::string names;
    for (const std::string& c : cameras) names += (names.empty() ? "" : ",") + c;
    flags.Fail("--camera " + camera + " is not in --data (it has " + names + ")");
  }
  const std::vector<int> episodes =
      ParseIndexRanges(flags, "episodes", episodes_text, static_cast<int>(d.data.episodes.size()));
  return flags.Check([&] { return models::LoadPixelSamples(d.data, *d.frames, camera, episodes, joints); });
}

// The samples' states rendered again from `camera` under c drawn from the dataset's own
// nuisance ranges (its render_config) times `nuisance_scale`.
std::vector<uint8_t> RenderedAgain(const Flags& flags, const PixelData& d, const models::PixelSamples& s,
                                   const std::string& camera, double nuisance_scale, uint64_t seed) {
  const nlohmann::json config = nlohmann::json::parse(d.data.metadata.observations.render_config_json, nullptr, false);
  models::RenderOptions options{.image_size = s.image_size};
  models::NuisanceRanges ranges;
  if (!config.is_object() || !config.contains("nuisance_ranges")) {
    flags.Fail("--data's render_config does not say how its c was drawn (nuisance_ranges); render it again with "
               "hpn generate --render");
  }
  if (config.contains("supersampling") && config["supersampling"].is_number_integer()) {
    options.supersampling = config["supersampling"].get<int>();
  }
  flags.CheckFlag("data", [&] { ranges = models::NuisanceRanges::FromJson(config["nuisance_ranges"]).Scaled(nuisance_scale); });
  return flags.Check([&] {
    auto r = worlds::SceneOfDataset(d.data.metadata, options);
    std::mt19937_64 rng(seed);
    return models::RenderUnderDrawnNuisance(*r, s.states, r->CameraIndex(camera), ranges, rng);
  });
}

// --nuisance-scale: in [0, 2] as hpn generate's, and only with the switch that renders.
void CheckNuisanceScale(const Flags& flags, double scale, bool renders, const std::string& switch_flag) {
  if (!(scale >= 0.0 && scale <= 2.0)) {
    flags.Fail("--nuisance-scale must be in [0, 2], not " + hpn::internal::FormatValue(scale));
  }
  if (!renders && flags.Given("nuisance-scale") && !flags.Defaulted("nuisance-scale")) {
    flags.Fail("--nuisance-scale needs " + switch_flag);
  }
}

}  // namespace

int RunPixelTrain(const Args& args) {
  std::string data_path, out, camera = "cam0", channels = "32,64,64", episodes;
  int joints = 7;
  double nuisance_scale = 1.0;
  models::PixelTraining t;
  Flags flags("pixel train", "--data D [--camera cam0] [--episodes 0-31] [--appearance-weight W] [--seed S] [options] --out M");
  flags.Required("data", &data_path, "rendered dataset (hpn generate --render)")
      .Add("camera", &camera, "the camera whose frames are trained on")
      .Optional("episodes", &episodes, "episodes to train on, e.g. 0-31 (default: all)")
      .Add("joints", &joints, "the state's first N dimensions are the joints read from the frames (arm7: all 7)")
      .Add("channels", &channels, "the encoder's three convolution widths")
      .Add("latent", &t.network.latent, "width of z = Enc(o)")
      .Add("epochs", &t.epochs, "epochs")
      .Add("batch-size", &t.batch_size, "minibatch", "batch_size")
      .Add("lr", &t.learning_rate, "Adam learning rate", "learning_rate")
      .Add("hinge", &t.hinge_weight, "wrong-action hinge weight (0: off)", "hinge_weight")
      .Add("hinge-margin", &t.hinge_margin, "wrong-action hinge margin", "hinge_margin")
      .Add("motion-quantile", &t.motion_quantile, "train on transitions at or above this |j' - j| quantile",
           "motion_quantile")
      .Add("appearance-weight", &t.appearance_weight,
           "appearance-consistency weight on Enc (0: off; renders the training states again under new c)",
           "appearance_weight")
      .Add("nuisance-scale", &nuisance_scale, "with --appearance-weight: the redrawn c's ranges, times the dataset's own")
      .Add("seed", &t.seed, "initialisation, minibatches and the redrawn c")
      .Required("out", &out, "model file to write (JSON)")
      .Switch("quiet,q", "no progress bar");
  if (!flags.Parse(args)) return 0;
  const std::vector<int> widths = ParseWidths(flags, "channels", channels);
  if (widths.size() != 3) flags.Fail("--channels must name three widths, not '" + channels + "'");
  std::copy(widths.begin(), widths.end(), t.network.channels.begin());
  flags.Check([&] { t.Validate(); });
  CheckNuisanceScale(flags, nuisance_scale, t.appearance_weight > 0.0, "--appearance-weight");
  flags.CheckOutput("out", out);
  const bool quiet = flags.Given("quiet");

  const PixelData d = ReadPixelData(flags, "data", data_path);
  models::PixelSamples samples = LoadSamples(flags, d, camera, joints, episodes);
  if (t.appearance_weight > 0.0) {
    samples.appearance_frames = RenderedAgain(flags, d, samples, camera, nuisance_scale, DeriveSeed(t.seed, 3));
  }
  ProgressBar bar("train pixel model", t.epochs, !quiet);
  const models::PixelModel model = flags.Check([&] {
    return models::TrainPixelModel(samples, t, [&](int epoch, double) { bar.Update(epoch); });
  });
  bar.Finish();
  nlohmann::json config = t.ToJson();
  config["camera"] = camera;
  config["episodes"] = episodes.empty() ? "all" : episodes;
  if (t.appearance_weight > 0.0) config["nuisance_scale"] = nuisance_scale;
  models::SavePixelModel(model, ModelRecord("pixel train", t.seed, config, data_path, d.data), out);
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "trained the pixel model on %lld %s frames (%lld after the motion filter), "
                 "final loss %.4g; wrote %s\n", static_cast<long long>(samples.size()), camera.c_str(),
                 static_cast<long long>(model.num_train_samples), model.train_loss.back(), out.c_str());
  }
  return 0;
}

int RunPixelEval(const Args& args) {
  std::string model_path, data_path, out, camera = "cam0", episodes;
  uint64_t seed = 0;
  double nuisance_scale = 1.0;
  Flags flags("pixel eval", "--model M --data D [--camera cam0] [--episodes 32-63] [--appearance] --out R");
  flags.Required("model", &model_path, "pixel model file (hpn pixel train)")
      .Required("data", &data_path, "rendered dataset (hpn generate --render)")
      .Add("camera", &camera, "the camera whose frames are read")
      .Optional("episodes", &episodes, "episodes to read, e.g. 32-63 (default: all)")
      .Switch("appearance", "also render the states again under c drawn anew (do(c)) and read those")
      .Add("nuisance-scale", &nuisance_scale, "with --appearance: the drawn c's ranges, times the dataset's own")
      .Add("seed", &seed, "the action shuffle and the drawn c")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "no output but the report");
  if (!flags.Parse(args)) return 0;
  CheckNuisanceScale(flags, nuisance_scale, flags.Given("appearance"), "--appearance");
  flags.CheckOutput("out", out);
  const models::PixelModel model = flags.Load("model", [&] { return models::LoadPixelModel(model_path); });
  const PixelData d = ReadPixelData(flags, "data", data_path);
  if (model.network.spec().joints > d.data.metadata.state.size()) {
    flags.Fail("--model reads " + std::to_string(model.network.spec().joints) + " joints, but --data's state has " +
               std::to_string(d.data.metadata.state.size()) + " dimensions");
  }
  WarnIfTrainedElsewhere(model_path, d.data.metadata);
  const models::PixelSamples all = LoadSamples(flags, d, camera, model.network.spec().joints, episodes);
  if (all.image_size != model.network.spec().image_size || all.actions.rows() != model.network.spec().actions) {
    flags.Fail("--model reads " + std::to_string(model.network.spec().image_size) + " px frames and " +
               std::to_string(model.network.spec().actions) + " action dimensions, but --data has " +
               std::to_string(all.image_size) + " px and " + std::to_string(all.actions.rows()));
  }
  // Evaluated as the model was trained: the transitions at or above its motion threshold.
  const models::PixelSamples s = all.Select(models::MovingSamples(all, model.motion_threshold));
  if (s.size() < 2) flags.Fail("--data has fewer than two transitions at or above the model's motion threshold");
  std::vector<int64_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(DeriveSeed(seed, 0));
  Shuffle(order, rng);
  Eigen::MatrixXd shuffled(s.actions.rows(), s.size());
  for (int64_t i = 0; i < s.size(); ++i) shuffled.col(i) = s.actions.col(order[i]);

  Eigen::MatrixXd joints, next_clean, next_wrong, unused;
  model.Predict(s, s.actions, &joints, &next_clean);
  model.Predict(s, shuffled, &unused, &next_wrong);
  const auto mse = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) { return (x - y).colwise().squaredNorm().mean(); };
  const double clean = mse(next_clean, s.next_joints);
  nlohmann::json report = {
      {"next_joint_mse", {{"clean", clean}, {"wrong_action", mse(next_wrong, s.next_joints)}}},
      {"ratios", {{"wrong_action", mse(next_wrong, s.next_joints) / clean}}},
      {"sensitivity", {{"wrong_action", mse(next_wrong, next_clean) / clean}}},
      {"probe_mse", mse(joints, s.joints)},
      {"evaluated_samples", s.size()},
      {"all_samples", all.size()}};
  if (flags.Given("appearance")) {
    const std::vector<uint8_t> recoloured = RenderedAgain(flags, d, s, camera, nuisance_scale, DeriveSeed(seed, 1));
    model.Predict(s, s.actions, &unused, &next_wrong, &recoloured);
    report["next_joint_mse"]["appearance"] = mse(next_wrong, s.next_joints);
    report["ratios"]["appearance"] = mse(next_wrong, s.next_joints) / clean;
    report["sensitivity"]["appearance"] = mse(next_wrong, next_clean) / clean;
  }
  studies::StampReport(report, "pixel_eval", "pixel eval",
                       {{"model", model_path}, {"data", data_path}, {"camera", camera},
                        {"episodes", episodes.empty() ? "all" : episodes}, {"seed", seed},
                        {"appearance", flags.Given("appearance")},
                        {"nuisance_scale", flags.Given("appearance") ? nlohmann::json(nuisance_scale) : nlohmann::json(nullptr)},
                        {"evaluated", "transitions at or above the model's motion threshold"},
                        {"model_training", model.training.ToJson()}});
  WriteJsonReport(report, out);
  if (!flags.Given("quiet")) {
    std::FILE* stream = Flags::SummaryStream(out);
    std::fprintf(stream, "%lld transitions: next-joint MSE %.4g, wrong_action ratio %.3f%s\n",
                 static_cast<long long>(s.size()), clean, report["ratios"]["wrong_action"].get<double>(),
                 flags.Given("appearance")
                     ? (", appearance ratio " + Figure(report["ratios"]["appearance"])).c_str()
                     : "");
    std::fprintf(stream, "wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
