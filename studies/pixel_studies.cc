#include "hpn/studies/pixel_studies.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "hpn/studies/pixel_physics.h"
#include "hpn/internal/check.h"
#include "hpn/models/model_training.h"
#include "hpn/models/pixels/observation_model.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/worlds/world_registry.h"

namespace hpn::studies {

namespace {

// Streams of DeriveSeed(pipeline seed, stream).
enum Stream : uint64_t {
  kWorld = 0, kRender = 1, kSplit = 2, kTraining = 3, kShuffle = 4, kAppearanceCam0 = 5, kOracle = 6, kAppearanceCam1 = 7,
  kLatentOnly = 8, kEntangled = 9, kAdaptationSplit = 10, kShots = 11, kHabits = 12, kScoring = 13,
  kCandidateFrames = 14, kAppearanceTrain = 15,
  kAdaptation = 1000  // + N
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
std::vector<int> HeldOutEpisodes(const char* who, const Dataset& data, double fraction, uint64_t seed) {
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
    hpn::internal::ThrowInvalidArgument(who, "world",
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

// One seed's rendered corpus and its split.
struct PixelCorpus {
  std::shared_ptr<const worlds::World> world;
  int pose = 0;  // the leading state variables the pixel models read
  Dataset data;
  models::RenderConfig rendering;
  std::unique_ptr<ObservationReader> frames;
  std::vector<int> train_episodes, test_episodes;
};

// The corpus's world scene at its rendering's size (Validate has checked there is one).
std::unique_ptr<models::ObservationModel> Scene(const PixelCorpus& c) { return c.world->Scene(c.rendering.options); }

// The corpus of `seed`: read from folder/pixels_seed<S>.h5 when that file holds the same
// world and rendering configuration, rendered (and written there) otherwise.
PixelCorpus PrepareCorpus(const char* who, const PixelStudyOptions& o, uint64_t seed, const std::filesystem::path& folder,
                          const StudyContext& context) {
  PixelCorpus c;
  c.world = o.MakeWorld();
  c.pose = c.world->pose_dims();
  c.data = c.world->Generate(DeriveSeed(seed, kWorld));
  c.rendering = o.rendering;
  c.rendering.seed = DeriveSeed(seed, kRender);
  const std::filesystem::path corpus = folder / ("pixels_seed" + std::to_string(seed) + ".h5");
  bool cached = false;
  if (std::filesystem::exists(corpus)) {
    try {
      const ObservationReader existing(corpus);
      cached = existing.metadata().world_config_json == c.data.metadata.world_config_json &&
               existing.metadata().observations.render_config_json == c.rendering.ToJson().dump() &&
               existing.num_episodes() == static_cast<int>(c.data.episodes.size());
    } catch (const std::exception&) {
      cached = false;  // unreadable: render it again
    }
  }
  const int episodes = static_cast<int>(c.data.episodes.size());
  if (!cached) {
    const auto scene = Scene(c);
    models::WriteRenderedDataset(c.data, *scene, corpus, c.rendering, [&](int done) {
      context.Progress("render seed " + std::to_string(seed), done, episodes);
    });
  }
  c.frames = std::make_unique<ObservationReader>(corpus);
  c.test_episodes = HeldOutEpisodes(who, c.data, o.test_fraction, DeriveSeed(seed, kSplit));
  for (int e = 0; e < episodes; ++e) {
    if (!std::binary_search(c.test_episodes.begin(), c.test_episodes.end(), e)) c.train_episodes.push_back(e);
  }
  return c;
}

// o~ for the appearance-consistency term: the states of `train` that the motion filter at
// `motion_quantile` keeps, rendered again from cam0 under freshly drawn c (the ones it
// drops are never trained on, so their own frame stands in rather than a second render).
void AddAppearanceFrames(const PixelCorpus& c, double motion_quantile, uint64_t seed, models::PixelSamples* train) {
  const std::vector<int64_t> kept = models::MovingSamples(*train, models::MotionThreshold(*train, motion_quantile));
  auto r = Scene(c);
  std::mt19937_64 rng(DeriveSeed(seed, kAppearanceTrain));
  Eigen::MatrixXd states(train->states.rows(), static_cast<Eigen::Index>(kept.size()));  // the states alone, not Select's frames
  for (size_t k = 0; k < kept.size(); ++k) states.col(static_cast<Eigen::Index>(k)) = train->states.col(kept[k]);
  const std::vector<uint8_t> rendered =
      models::RenderUnderDrawnNuisance(*r, states, r->CameraIndex("cam0"), c.rendering.ranges, rng);
  train->appearance_frames = train->frames;
  const size_t bytes = train->frame_bytes();
  for (size_t k = 0; k < kept.size(); ++k) {
    std::copy_n(rendered.data() + k * bytes, bytes, train->appearance_frames.data() + kept[k] * bytes);
  }
}

// The joint-primary model on `train` (its appearance term at `appearance_weight`).
models::PixelModel TrainJointPrimary(const PixelStudyOptions& o, const models::PixelSamples& train, uint64_t seed,
                                     const StudyContext& context, double appearance_weight) {
  models::PixelTraining training = o.training;
  training.appearance_weight = appearance_weight;
  training.seed = DeriveSeed(seed, kTraining);
  return models::TrainPixelModel(train, training, [&](int epoch, double) {
    context.Progress("train pixel model seed " + std::to_string(seed), epoch, training.epochs);
  });
}

models::PixelModel TrainJointPrimary(const PixelStudyOptions& o, const models::PixelSamples& train, uint64_t seed,
                                     const StudyContext& context) {
  return TrainJointPrimary(o, train, seed, context, o.training.appearance_weight);
}

// The cam0 training samples of corpus c, with o~ when the training's appearance term (or,
// with_curve, the nuisance study's curve) has a positive weight.
models::PixelSamples TrainingSamples(const PixelStudyOptions& o, const PixelCorpus& c, const std::vector<int>& episodes,
                                     uint64_t seed, bool next_frames, bool with_curve) {
  models::PixelSamples train = models::LoadPixelSamples(c.data, *c.frames, "cam0", episodes, c.pose, next_frames);
  bool appearance = o.training.appearance_weight > 0.0;
  for (const double w : o.appearance_weights) appearance = appearance || (with_curve && w > 0.0);
  if (appearance) AddAppearanceFrames(c, o.training.motion_quantile, seed, &train);
  return train;
}

// The episodes of `data` at `indices`, with its metadata.
Dataset EpisodesOf(const Dataset& data, const std::vector<int>& indices) {
  Dataset out;
  out.metadata = data.metadata;
  for (int e : indices) out.episodes.push_back(data.episodes[e]);
  return out;
}

// The proprioceptive oracle: hpn's f on the whole state, on the given episodes.
models::DynamicsModel TrainOracle(const Dataset& data, const std::vector<int>& episodes, uint64_t seed) {
  const Dataset train_data = EpisodesOf(data, episodes);
  models::DynamicsTraining dynamics;
  dynamics.train.seed = DeriveSeed(seed, kOracle);
  return models::FitDynamicsModel(train_data, models::DynamicsSpec{}, dynamics).model;
}

// A model's next-joint prediction from o_t (the samples' frames or `frames`) and a_t.
using NextJoints = std::function<Eigen::MatrixXd(const models::PixelSamples&, const Eigen::MatrixXd& actions,
                                                 const std::vector<uint8_t>* frames)>;

// The evaluation inputs every model is read out on.
struct NuisanceInputs {
  const models::PixelSamples* cam0;
  const models::PixelSamples* cam1;
  const std::vector<uint8_t>* recoloured0;
  const std::vector<uint8_t>* recoloured1;
  const Eigen::MatrixXd* shuffled;
};

// ratios.*, sensitivity.* and next_joint_mse.* of one model (docs/method.md §7).
NuisanceReadout NuisanceReadouts(const NextJoints& predict, const NuisanceInputs& in) {
  const models::PixelSamples& cam0 = *in.cam0;
  const models::PixelSamples& cam1 = *in.cam1;
  const Eigen::MatrixXd next_clean = predict(cam0, cam0.actions, nullptr);
  const Eigen::MatrixXd next_wrong = predict(cam0, *in.shuffled, nullptr);
  const Eigen::MatrixXd next_appearance = predict(cam0, cam0.actions, in.recoloured0);
  const Eigen::MatrixXd next_cam1 = predict(cam1, cam1.actions, nullptr);
  const Eigen::MatrixXd next_cam1_appearance = predict(cam1, cam1.actions, in.recoloured1);
  NuisanceReadout r;
  NextJointMse& mse = r.next_joint_mse;
  mse.clean = MeanSquaredDistance(next_clean, cam0.next_joints);
  mse.wrong_action = MeanSquaredDistance(next_wrong, cam0.next_joints);
  mse.appearance = MeanSquaredDistance(next_appearance, cam0.next_joints);
  mse.second_camera = MeanSquaredDistance(next_cam1, cam1.next_joints);
  mse.appearance_second_camera = MeanSquaredDistance(next_cam1_appearance, cam1.next_joints);
  r.ratios = {mse.wrong_action / mse.clean, mse.appearance / mse.clean, mse.second_camera / mse.clean,
              mse.appearance_second_camera / mse.second_camera};
  // How far the prediction itself moves, paired per transition, over the clean error:
  // ~0 for a model that ignores c, whatever c the held-out frames had.
  r.sensitivity = {MeanSquaredDistance(next_wrong, next_clean) / mse.clean,
                   MeanSquaredDistance(next_appearance, next_clean) / mse.clean,
                   MeanSquaredDistance(next_cam1_appearance, next_cam1) / mse.second_camera};
  return r;
}

// The share of Enc's variance over the evaluated frames that comes from c:
// (1/2) mean |Enc(o~) - Enc(o)|^2 / mean |Enc(o) - mean Enc(o)|^2. o~ is the same state
// under an independent draw of c, so half the squared change estimates the variance c
// alone causes at fixed z; the denominator is the total (states and c: the held-out
// frames' own c is drawn from the same ranges). ~0 for an encoder that ignores c, ~1 for
// one that sees nothing else; dimensionless, so the three models' encoders compare.
// An encoder whose output does not vary over the frames (collapsed) has no share: null.
std::optional<double> AppearanceShare(const Eigen::MatrixXd& z, const Eigen::MatrixXd& z_recoloured) {
  const double spread = (z.colwise() - z.rowwise().mean()).colwise().squaredNorm().mean();
  if (!(spread > 0.0)) return std::nullopt;
  return 0.5 * MeanSquaredDistance(z_recoloured, z) / spread;
}

// A baseline's readouts: through its probe, and in its own latent space against Enc(o').
BaselineReadout BaselineReadouts(const models::PixelBaselineModel& m, const NuisanceInputs& in) {
  BaselineReadout out;
  static_cast<NuisanceReadout&>(out) = NuisanceReadouts(
      [&](const models::PixelSamples& s, const Eigen::MatrixXd& a, const std::vector<uint8_t>* f) {
        return m.PredictAfter(s, {a}, f);
      },
      in);
  const models::PixelSamples& cam0 = *in.cam0;
  const Eigen::MatrixXd target = m.Encode(cam0, &cam0.next_frames);
  const Eigen::MatrixXd clean = m.PredictLatentAfter(cam0, {cam0.actions});
  const Eigen::MatrixXd wrong = m.PredictLatentAfter(cam0, {*in.shuffled});
  const Eigen::MatrixXd appearance = m.PredictLatentAfter(cam0, {cam0.actions}, in.recoloured0);
  out.latent_mse_clean = MeanSquaredDistance(clean, target);
  out.latent_wrong_action_ratio = MeanSquaredDistance(wrong, target) / out.latent_mse_clean;
  out.latent_wrong_action_sensitivity = MeanSquaredDistance(wrong, clean) / out.latent_mse_clean;
  out.latent_appearance_sensitivity = MeanSquaredDistance(appearance, clean) / out.latent_mse_clean;
  out.encoder_appearance_share = AppearanceShare(m.Encode(cam0), m.Encode(cam0, in.recoloured0));
  out.latent_spread = m.latent_spread;
  out.latent_spread_over_initial = m.latent_spread / m.initial_latent_spread;
  out.latent_effective_dims = m.latent_effective_dims;
  out.initial_latent_effective_dims = m.initial_latent_effective_dims;
  out.probe_train_mse = m.probe_train_mse;
  out.final_train_loss = m.train_loss.back();
  return out;
}

// The evaluated transitions of a corpus: held-out, at or above the motion threshold.
struct EvaluationSet {
  models::PixelSamples all_cam0;  // every held-out transition (the multistep windows start among them)
  std::vector<int64_t> moving;    // indices into all_cam0
  models::PixelSamples cam0;      // all_cam0 at `moving`, with next frames
};

EvaluationSet Evaluated(const PixelCorpus& c, double motion_threshold, bool next_frames) {
  EvaluationSet e;
  e.all_cam0 = models::LoadPixelSamples(c.data, *c.frames, "cam0", c.test_episodes, c.pose, next_frames);
  e.moving = models::MovingSamples(e.all_cam0, motion_threshold);
  e.cam0 = e.all_cam0.Select(e.moving);
  return e;
}

PixelNuisanceRun NuisanceRun(const PixelStudyOptions& o, uint64_t seed, const std::filesystem::path& folder,
                             const StudyContext& context) {
  const PixelCorpus c = PrepareCorpus("RunPixelNuisanceStudy", o, seed, folder, context);
  const models::PixelSamples train = TrainingSamples(o, c, c.train_episodes, seed, o.baselines, /*with_curve=*/true);
  const models::PixelModel model = TrainJointPrimary(o, train, seed, context);
  const EvaluationSet eval = Evaluated(c, model.motion_threshold, o.baselines);
  const models::PixelSamples& cam0 = eval.cam0;
  const models::PixelSamples cam1 =
      models::LoadPixelSamples(c.data, *c.frames, "cam1", c.test_episodes, c.pose).Select(eval.moving);

  // do(c): the same states drawn again, each under a fresh c from the corpus's ranges.
  auto r = Scene(c);
  std::mt19937_64 appearance0(DeriveSeed(seed, kAppearanceCam0)), appearance1(DeriveSeed(seed, kAppearanceCam1));
  const std::vector<uint8_t> recoloured0 =
      models::RenderUnderDrawnNuisance(*r, cam0.states, r->CameraIndex("cam0"), c.rendering.ranges, appearance0);
  const std::vector<uint8_t> recoloured1 =
      models::RenderUnderDrawnNuisance(*r, cam1.states, r->CameraIndex("cam1"), c.rendering.ranges, appearance1);
  const Eigen::MatrixXd shuffled = ShuffledColumns(cam0.actions, DeriveSeed(seed, kShuffle));
  const NuisanceInputs inputs{&cam0, &cam1, &recoloured0, &recoloured1, &shuffled};

  PixelNuisanceRun out;
  static_cast<NuisanceReadout&>(out) = NuisanceReadouts(
      [&](const models::PixelSamples& s, const Eigen::MatrixXd& a, const std::vector<uint8_t>* f) {
        return model.PredictAfter(s, {a}, f);
      },
      inputs);
  Eigen::MatrixXd joints, unused;
  model.Predict(cam0, cam0.actions, &joints, &unused);
  const models::DynamicsModel oracle = TrainOracle(c.data, c.train_episodes, seed);
  out.next_joint_mse.oracle =
      MeanSquaredDistance(oracle.PredictBatch(cam0.states, cam0.actions).topRows(c.pose), cam0.next_joints);
  out.probe_mse = MeanSquaredDistance(joints, cam0.joints);
  out.encoder_appearance_share = AppearanceShare(model.Encode(cam0), model.Encode(cam0, &recoloured0));
  out.train_samples = model.num_train_samples;
  out.test_samples = cam0.size();
  out.test_episodes = static_cast<int64_t>(c.test_episodes.size());
  out.motion_threshold = model.motion_threshold;
  out.final_train_loss = model.train_loss.back();
  if (o.baselines) {
    out.baselines.emplace();
    for (const models::PixelBaseline kind : {models::PixelBaseline::kLatentOnly, models::PixelBaseline::kEntangled}) {
      models::PixelBaselineTraining training = o.baseline;
      training.kind = kind;
      training.seed = DeriveSeed(seed, kind == models::PixelBaseline::kLatentOnly ? kLatentOnly : kEntangled);
      const std::string name = ToString(kind);
      const models::PixelBaselineModel baseline = models::TrainPixelBaseline(train, training, [&](int epoch, double) {
        context.Progress("train " + name + " seed " + std::to_string(seed), epoch, training.epochs);
      });
      (*out.baselines)[name] = BaselineReadouts(baseline, inputs);
    }
  }
  if (!o.appearance_weights.empty()) out.appearance_curve.emplace();
  for (const double w : o.appearance_weights) {
    // Same seed, corpus and minibatches at every weight: only the term's weight differs.
    std::optional<models::PixelModel> retrained;
    if (w != o.training.appearance_weight) retrained = TrainJointPrimary(o, train, seed, context, w);
    const models::PixelModel& m = retrained ? *retrained : model;
    const NuisanceReadout readouts = NuisanceReadouts(
        [&](const models::PixelSamples& s, const Eigen::MatrixXd& a, const std::vector<uint8_t>* f) {
          return m.PredictAfter(s, {a}, f);
        },
        inputs);
    (*out.appearance_curve)[AppearanceCurveKey(w)] = {w, readouts.ratios, readouts.sensitivity,
                                                      readouts.next_joint_mse.clean,
                                                      AppearanceShare(m.Encode(cam0), m.Encode(cam0, &recoloured0))};
  }
  return out;
}

// The multistep windows: (held-out sample index, start) pairs with H more steps in the episode.
struct Windows {
  std::vector<int64_t> samples;           // indices into all_cam0 (o_t and j_t of the start)
  std::vector<Eigen::MatrixXd> own, donor;  // H action steps, A x windows each
  Eigen::MatrixXd target;                 // j_{t+H}
};

Windows DrawWindows(const Dataset& data, const EvaluationSet& eval, int horizon, int max_windows, std::mt19937_64& rng) {
  Windows w;
  for (const int64_t i : eval.moving) {
    const Episode& e = data.episodes[eval.all_cam0.episodes[i]];
    if (eval.all_cam0.steps[i] + horizon <= e.num_transitions()) w.samples.push_back(i);
  }
  if (w.samples.size() < 2) {
    hpn::internal::ThrowInvalidArgument("RunPixelMultistepStudy", "horizons",
                                        "holds " + std::to_string(horizon) + ", but fewer than two evaluated transitions have " +
                                            std::to_string(horizon) + " more steps in their episode.");
  }
  Shuffle(w.samples, rng);
  if (static_cast<int64_t>(w.samples.size()) > max_windows) w.samples.resize(max_windows);
  const int64_t n = static_cast<int64_t>(w.samples.size());
  const int actions = static_cast<int>(data.metadata.action.size());
  w.own.assign(horizon, Eigen::MatrixXd(actions, n));
  w.donor.assign(horizon, Eigen::MatrixXd(actions, n));
  w.target.resize(eval.all_cam0.joints.rows(), n);
  // Each window's donor: the next window of the shuffled list (another start, usually
  // another episode), as the proprioceptive multistep readout draws them.
  for (int64_t k = 0; k < n; ++k) {
    const int64_t i = w.samples[k], d = w.samples[(k + 1) % n];
    const Episode& e = data.episodes[eval.all_cam0.episodes[i]];
    const Episode& de = data.episodes[eval.all_cam0.episodes[d]];
    const int64_t t = eval.all_cam0.steps[i], dt = eval.all_cam0.steps[d];
    for (int h = 0; h < horizon; ++h) {
      w.own[h].col(k) = e.actions.col(t + h);
      w.donor[h].col(k) = de.actions.col(dt + h);
    }
    w.target.col(k) = e.next_states.col(t + horizon - 1).head(w.target.rows());
  }
  return w;
}

// f unrolled from the whole states z over the action steps: the pose rows of the last.
Eigen::MatrixXd UnrollOracle(const models::DynamicsModel& f, Eigen::MatrixXd z, const std::vector<Eigen::MatrixXd>& steps,
                             int pose) {
  for (const Eigen::MatrixXd& a : steps) z = f.PredictBatch(z, a);
  return z.topRows(pose);
}

PixelMultistepRun MultistepRun(const PixelStudyOptions& o, uint64_t seed, const std::filesystem::path& folder,
                               const StudyContext& context) {
  const PixelCorpus c = PrepareCorpus("RunPixelMultistepStudy", o, seed, folder, context);
  const models::PixelSamples train = TrainingSamples(o, c, c.train_episodes, seed, /*next_frames=*/false, /*with_curve=*/false);
  const models::PixelModel model = TrainJointPrimary(o, train, seed, context);
  const models::DynamicsModel oracle = TrainOracle(c.data, c.train_episodes, seed);
  const EvaluationSet eval = Evaluated(c, model.motion_threshold, false);
  auto r = Scene(c);
  std::mt19937_64 window_rng(DeriveSeed(seed, kShuffle)), appearance_rng(DeriveSeed(seed, kAppearanceCam0));
  PixelMultistepRun out;
  for (const int h : o.horizons) {
    const Windows w = DrawWindows(c.data, eval, h, o.max_windows, window_rng);
    const models::PixelSamples starts = eval.all_cam0.Select(w.samples);
    const std::vector<uint8_t> recoloured =
        models::RenderUnderDrawnNuisance(*r, starts.states, r->CameraIndex("cam0"), c.rendering.ranges, appearance_rng);
    const Eigen::MatrixXd clean = model.PredictAfter(starts, w.own);
    const double mse_true = MeanSquaredDistance(clean, w.target);
    const double mse_wrong = MeanSquaredDistance(model.PredictAfter(starts, w.donor), w.target);
    const Eigen::MatrixXd appearance = model.PredictAfter(starts, w.own, &recoloured);
    const double mse_appearance = MeanSquaredDistance(appearance, w.target);
    const double oracle_true = MeanSquaredDistance(UnrollOracle(oracle, starts.states, w.own, c.pose), w.target);
    const double oracle_wrong = MeanSquaredDistance(UnrollOracle(oracle, starts.states, w.donor, c.pose), w.target);
    const std::string key = std::to_string(h);
    out.wrong_action_ratio[key] = mse_wrong / mse_true;
    out.appearance_ratio[key] = mse_appearance / mse_true;
    out.appearance_sensitivity[key] = MeanSquaredDistance(appearance, clean) / mse_true;
    out.mse_true[key] = mse_true;
    out.mse_wrong_action[key] = mse_wrong;
    out.mse_appearance[key] = mse_appearance;
    out.oracle_wrong_action_ratio[key] = oracle_wrong / oracle_true;
    out.oracle_mse_true[key] = oracle_true;
    out.windows[key] = static_cast<int64_t>(w.samples.size());
    context.Progress("multistep seed " + std::to_string(seed), static_cast<int>(out.windows.size()),
                     static_cast<int>(o.horizons.size()));
  }
  out.horizons = o.horizons;
  return out;
}

PixelAdaptationRun AdaptationRun(const PixelStudyOptions& o, uint64_t seed, const std::filesystem::path& folder,
                                 const StudyContext& context) {
  const PixelCorpus c = PrepareCorpus("RunPixelAdaptationStudy", o, seed, folder, context);
  // Held-out operators, drawn per seed; of their episodes, one per (operator, task) pair
  // is evaluated and the rest are the pool the shots come from.
  const int operators = c.data.metadata.num_operators();
  std::vector<int> operator_order(operators);
  std::iota(operator_order.begin(), operator_order.end(), 0);
  std::mt19937_64 split_rng(DeriveSeed(seed, kAdaptationSplit));
  Shuffle(operator_order, split_rng);
  const std::vector<int> held_out(operator_order.begin(), operator_order.begin() + o.adaptation_operators);
  const auto is_held_out = [&](int op) { return std::find(held_out.begin(), held_out.end(), op) != held_out.end(); };
  std::vector<int> pretrain_episodes, pool_episodes, test_episodes, order(c.data.episodes.size());
  std::iota(order.begin(), order.end(), 0);
  Shuffle(order, split_rng);
  std::map<std::pair<int, int>, bool> evaluated_pair;
  for (const int e : order) {
    const Episode& ep = c.data.episodes[e];
    if (!is_held_out(ep.operator_id)) {
      pretrain_episodes.push_back(e);
    } else if (!evaluated_pair[{ep.operator_id, ep.task_id}]) {
      evaluated_pair[{ep.operator_id, ep.task_id}] = true;
      test_episodes.push_back(e);
    } else {
      pool_episodes.push_back(e);
    }
  }
  for (auto* list : {&pretrain_episodes, &pool_episodes, &test_episodes}) std::sort(list->begin(), list->end());
  if (pool_episodes.empty()) {
    hpn::internal::ThrowInvalidArgument("RunPixelAdaptationStudy", "world",
                                        "has one episode per (operator, task): the held-out operators have none left to "
                                        "adapt on (use episodes_per_operator_task >= 2).");
  }

  const models::PixelSamples pretrain = TrainingSamples(o, c, pretrain_episodes, seed, /*next_frames=*/false, /*with_curve=*/false);
  const models::PixelModel pretrained = TrainJointPrimary(o, pretrain, seed, context);
  const models::PixelSamples pool_all = models::LoadPixelSamples(c.data, *c.frames, "cam0", pool_episodes, c.pose);
  std::vector<int64_t> pool_order = models::MovingSamples(pool_all, pretrained.motion_threshold);
  std::mt19937_64 shot_rng(DeriveSeed(seed, kShots));
  Shuffle(pool_order, shot_rng);
  const models::PixelSamples test_all = models::LoadPixelSamples(c.data, *c.frames, "cam0", test_episodes, c.pose);
  const models::PixelSamples test = test_all.Select(models::MovingSamples(test_all, pretrained.motion_threshold));
  const models::DynamicsModel oracle = TrainOracle(c.data, pretrain_episodes, seed);

  PixelAdaptationRun out;
  out.zero_shot = models::NextJointMse(pretrained, test, test.actions);
  out.oracle = MeanSquaredDistance(oracle.PredictBatch(test.states, test.actions).topRows(c.pose), test.next_joints);
  const std::vector<models::AdaptationRegime> regimes = {models::AdaptationRegime::kFreeze, models::AdaptationRegime::kFinetune,
                                                         models::AdaptationRegime::kScratch};
  const int total = static_cast<int>(o.shots.size() * regimes.size());
  int done = 0;
  for (const int n : o.shots) {
    if (n > static_cast<int64_t>(pool_order.size())) {
      hpn::internal::ThrowInvalidArgument("RunPixelAdaptationStudy", "shots",
                                          "holds " + std::to_string(n) + ", but the held-out operators have only " +
                                              std::to_string(pool_order.size()) + " moving transitions to adapt on.");
    }
    const models::PixelSamples shots = pool_all.Select(std::vector<int64_t>(pool_order.begin(), pool_order.begin() + n));
    for (const models::AdaptationRegime regime : regimes) {
      models::PixelAdaptation adaptation = o.adaptation;
      adaptation.regime = regime;
      adaptation.seed = DeriveSeed(seed, kAdaptation + static_cast<uint64_t>(n));
      const models::PixelModel adapted = models::AdaptPixelModel(pretrained, shots, adaptation);
      out.Of(regime)[std::to_string(n)] = models::NextJointMse(adapted, test, test.actions);
      context.Progress("adapt seed " + std::to_string(seed), ++done, total);
    }
  }
  out.shots = o.shots;
  out.held_out_operators = held_out;
  out.test_samples = test.size();
  out.pool_samples = static_cast<int64_t>(pool_order.size());
  out.pretrain_samples = pretrained.num_train_samples;
  return out;
}

PixelScoringRun ScoringRun(const PixelStudyOptions& o, uint64_t seed, const std::filesystem::path& folder,
                           const StudyContext& context) {
  const PixelCorpus c = PrepareCorpus("RunPixelScoringStudy", o, seed, folder, context);
  const models::PixelSamples train = TrainingSamples(o, c, c.train_episodes, seed, /*next_frames=*/false, /*with_curve=*/false);
  const models::PixelModel model = TrainJointPrimary(o, train, seed, context);
  const models::DynamicsModel f = TrainOracle(c.data, c.train_episodes, seed);
  const Dataset train_data = EpisodesOf(c.data, c.train_episodes), test_data = EpisodesOf(c.data, c.test_episodes);
  models::HabitModel habits, pooled;
  for (const bool is_pooled : {false, true}) {
    models::HabitTraining training = o.habit_training;
    training.train.seed = DeriveSeed(seed, kHabits + (is_pooled ? 100 : 0));
    models::HabitSpec spec;
    spec.pooled = is_pooled;
    (is_pooled ? pooled : habits) = models::FitHabitModel(train_data, spec, training).model;
  }
  context.Progress("habits seed " + std::to_string(seed), 1, 1);

  inference::ReverseScoringOptions scoring = o.scoring;
  scoring.seed = DeriveSeed(seed, kScoring);
  const inference::ReverseScoringResult proprio = inference::ScoreReverse(f, habits, pooled, test_data, scoring);
  auto renderer = Scene(c);
  const densities::DiagonalGaussian noise = studies::FitPixelNoise(model, train);
  studies::PixelPhysicsOptions frames;
  frames.ranges = c.rendering.ranges;
  frames.seed = DeriveSeed(seed, kCandidateFrames);
  scoring.physics = studies::MakePixelPhysicsLikelihood(model, *renderer, noise, frames);
  scoring.progress = [&](int64_t done, int64_t total) { context.Progress("pixel scoring seed " + std::to_string(seed), done, total); };
  const inference::ReverseScoringResult pixel = inference::ScoreReverse(f, habits, pooled, test_data, scoring);
  return {PixelScoringFigures::Of(pixel), PixelScoringFigures::Of(proprio), noise.sigma().mean(),
          f.noise().sigma().mean()};
}

// The study folder (work_dir, or a temp folder removed afterwards) around run(seed).
template <typename T>
SeededRuns<T> OverSeeds(const PixelStudyOptions& options,
                        const std::function<T(uint64_t, const std::filesystem::path&)>& run) {
  std::filesystem::path folder = options.work_dir;
  bool temporary = false;
  if (folder.empty()) {
    folder = std::filesystem::temp_directory_path() / ("hpn_pixels_" + std::to_string(std::random_device{}()));
    temporary = true;
  }
  std::filesystem::create_directories(folder);
  SeededRuns<T> out;
  try {
    out = RepeatOverSeeds<T>(options.seeds, SeedScope::kPipeline, nullptr,
                             [&](uint64_t seed) { return run(seed, folder); });
  } catch (...) {
    if (temporary) std::filesystem::remove_all(folder);
    throw;
  }
  if (temporary) std::filesystem::remove_all(folder);
  return out;
}

}  // namespace

PixelStudyOptions::PixelStudyOptions() {
  // Two episodes per (operator, task), so a held-out episode's pair stays in training
  // (HeldOutEpisodes): with one, the probe meets unseen postures and its error swamps the
  // action's effect (seed 0, before the split kept pairs: wrong-action ratio 1.23 with
  // one episode, 1.99 with two).
  rendering.redraw_every_frame = true;
  // Every candidate of every trial is rendered: 200 trials of M = 32 are 6,400 frames.
  scoring.num_trials = 200;
  habit_training.train.epochs = 30;
}

PixelStudyOptions PixelStudyOptions::Quick(std::string world) {
  PixelStudyOptions o;
  o.world = std::move(world);
  o.world_options = worlds::FindWorldType(o.world).quick_options;
  o.world_options["episodes_per_operator_task"] = 2;
  o.rendering.options.image_size = 32;
  o.training.network.channels = {8, 16, 16};
  o.training.network.latent = 32;
  o.training.epochs = 40;
  o.training.batch_size = 32;
  o.baseline.network = o.training.network;
  o.baseline.epochs = o.training.epochs;
  o.baseline.batch_size = o.training.batch_size;
  o.shots = {16, 32, 64};
  o.adaptation.steps = 150;
  o.adaptation.batch_size = 32;
  o.scoring.num_trials = 60;
  o.scoring.candidates.num_candidates = 16;
  return o;
}

std::unique_ptr<worlds::World> PixelStudyOptions::MakeWorld() const { return worlds::MakeWorld(world, world_options); }

void PixelStudyOptions::Validate() const {
  const std::unique_ptr<worlds::World> w = MakeWorld();
  if (!w->Scene(rendering.options)) {
    hpn::internal::ThrowInvalidArgument("PixelStudyOptions", "world", "is '" + w->name() + "', which has no camera scene.");
  }
  rendering.Validate();
  training.Validate();
  baseline.Validate();
  adaptation.Validate();
  scoring.Validate();
  habit_training.train.Validate();
  constexpr const char* kWho = "PixelStudyOptions";
  hpn::internal::CheckInRange(kWho, "test_fraction", test_fraction, 0.05, 0.5);
  if (horizons.empty()) hpn::internal::ThrowInvalidArgument(kWho, "horizons", "is empty.");
  for (const int h : horizons) hpn::internal::CheckInRange(kWho, "horizons", h, 1, 100000);
  hpn::internal::CheckInRange(kWho, "max_windows", max_windows, 2, 100000000);
  if (shots.empty()) hpn::internal::ThrowInvalidArgument(kWho, "shots", "is empty.");
  for (const int n : shots) hpn::internal::CheckInRange(kWho, "shots", n, 2, 100000000);
  for (size_t i = 0; i < appearance_weights.size(); ++i) {
    hpn::internal::CheckNonNegative(kWho, "appearance_weights", appearance_weights[i]);
    if (std::find(appearance_weights.begin(), appearance_weights.begin() + i, appearance_weights[i]) !=
        appearance_weights.begin() + i) {
      hpn::internal::ThrowInvalidArgument(kWho, "appearance_weights", "names " + AppearanceCurveKey(appearance_weights[i]) + " twice.");
    }
  }
  hpn::internal::CheckInRange(kWho, "adaptation_operators", adaptation_operators, 1, w->sizes().num_operators - 1);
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
  nlohmann::json baseline_training = baseline.ToJson();
  for (const char* drawn : {"seed", "objective", "encoder"}) baseline_training.erase(drawn);
  const std::unique_ptr<worlds::World> w = MakeWorld();
  nlohmann::json world_json = w->sizes().ToJson();
  world_json["name"] = w->name();
  return {{"world", world_json},
          {"rendering", render},
          {"training", train},
          {"baselines", baselines ? nlohmann::json(baseline_training) : nlohmann::json(nullptr)},
          {"test_fraction", test_fraction},
          {"evaluated", "held-out transitions at or above the model's motion threshold"},
          {"oracle", "residual MLP f(z, a) 256-256 tanh, hpn train dynamics defaults"}};
}

std::string AppearanceCurveKey(double weight) { return hpn::internal::FormatValue(weight); }

namespace {

// One run of a pixel study on a pipeline seed, in the study folder.
template <typename T>
using PixelRun = T (*)(const PixelStudyOptions&, uint64_t, const std::filesystem::path&, const StudyContext&);

// A pixel study: `run` over the pipeline seeds, then `finish` completes the report and its
// configuration (the options' own) before the stamp of `kind`.
template <typename T>
SeededRuns<T> RunPixelStudy(const PixelStudyOptions& options, const StudyContext& context, const char* kind,
                            PixelRun<T> run,
                            const std::function<void(nlohmann::json& report, nlohmann::json& config)>& finish) {
  options.Validate();
  SeededRuns<T> out = OverSeeds<T>(
      options, [&](uint64_t seed, const std::filesystem::path& folder) { return run(options, seed, folder, context); });
  nlohmann::json config = options.ToJson();
  finish(out.report, config);
  StampReport(out.report, kind, context.command, config);
  return out;
}

}  // namespace

PixelScoringFigures PixelScoringFigures::Of(const inference::ReverseScoringResult& r) {
  // A figure outside its scope (one operator, no pooled prior) is NaN in the result.
  const auto defined = [](double x) { return std::isfinite(x) ? std::optional<double>(x) : std::nullopt; };
  return {r.mass_gt_physics_only,
          r.mass_gt_correct_habit,
          defined(r.mass_gt_wrong_habit),
          defined(r.mass_gt_pooled_habit),
          r.mass_lift,
          defined(r.habit_specific_lift),
          defined(r.win_rate),
          r.top1_physics_only,
          r.top1_correct_habit,
          defined(r.top1_wrong_habit),
          defined(r.top1_pooled_habit),
          r.top1_chance,
          r.gt_feasible,
          r.effective_chance,
          static_cast<int64_t>(r.trials.size()),
          r.num_candidates};
}

std::vector<double> PixelNuisanceRun::AppearanceWeights() const {
  std::vector<double> weights;
  if (appearance_curve) {
    for (const auto& [key, point] : *appearance_curve) weights.push_back(point.appearance_weight);
  }
  std::sort(weights.begin(), weights.end());
  return weights;
}

const std::map<std::string, double>& PixelAdaptationRun::Of(models::AdaptationRegime regime) const {
  switch (regime) {
    case models::AdaptationRegime::kFreeze: return freeze;
    case models::AdaptationRegime::kFinetune: return finetune;
    case models::AdaptationRegime::kScratch: return scratch;
    default: break;
  }
  throw std::out_of_range(std::string("PixelAdaptationRun: the study does not run the ") +
                          models::ToString(regime) + " regime.");
}

SeededRuns<PixelNuisanceRun> RunPixelNuisanceStudy(const PixelStudyOptions& options, const StudyContext& context) {
  return RunPixelStudy<PixelNuisanceRun>(options, context, "pixel_nuisance", NuisanceRun,
                                         [&](nlohmann::json&, nlohmann::json& config) {
                                           if (!options.appearance_weights.empty()) {
                                             config["appearance_weights"] = options.appearance_weights;
                                           }
                                         });
}

SeededRuns<PixelMultistepRun> RunPixelMultistepStudy(const PixelStudyOptions& options, const StudyContext& context) {
  return RunPixelStudy<PixelMultistepRun>(options, context, "pixel_multistep", MultistepRun,
                                          [&](nlohmann::json&, nlohmann::json& config) {
                                            config.erase("baselines");
                                            config["horizons"] = options.horizons;
                                            config["max_windows"] = options.max_windows;
                                            config["donor"] =
                                                "the action sequence of another evaluated window (a cyclic shift of a "
                                                "shuffled list)";
                                          });
}

SeededRuns<PixelAdaptationRun> RunPixelAdaptationStudy(const PixelStudyOptions& options, const StudyContext& context) {
  return RunPixelStudy<PixelAdaptationRun>(
      options, context, "pixel_adaptation", AdaptationRun, [&](nlohmann::json& report, nlohmann::json& config) {
        // Which operators were held out differs per seed: per_seed says, a mean of ids would not.
        report.erase("held_out_operators");
        if (report["std"].is_object()) report["std"].erase("held_out_operators");
        config.erase("baselines");
        config["shots"] = options.shots;
        config["adaptation_operators"] = options.adaptation_operators;
        nlohmann::json adaptation = options.adaptation.ToJson();
        adaptation.erase("regime");
        adaptation.erase("seed");
        config["adaptation"] = adaptation;
        config["regimes"] = {"freeze", "finetune", "scratch"};
      });
}

SeededRuns<PixelScoringRun> RunPixelScoringStudy(const PixelStudyOptions& options, const StudyContext& context) {
  return RunPixelStudy<PixelScoringRun>(
      options, context, "pixel_scoring", ScoringRun, [&](nlohmann::json&, nlohmann::json& config) {
        config.erase("baselines");
        nlohmann::json scoring = options.scoring.ToJson();
        scoring.erase("seed");
        config["scoring"] = scoring;
        config["habit_training"] = options.habit_training.ToJson();
        config["pixel_physics"] =
            "l_phys = log N(j'; j_hat'(r(z, c), a), diag sigma^2), sigma from the model's training residuals; "
            "each candidate state rendered from cam0 under c drawn from the corpus's ranges";
      });
}

}  // namespace hpn::studies
