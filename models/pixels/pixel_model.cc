#include "hpn/models/pixels/pixel_model.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <tuple>

#include "hpn/internal/check.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/rng.h"
#include "pixel_batches.h"

namespace hpn::models {

using pixel_batches::GatherFrames;
using pixel_batches::Standardisation;
using pixel_batches::Standardise;

PixelSamples PixelSamples::Select(const std::vector<int64_t>& indices) const {
  const size_t expected = static_cast<size_t>(size()) * frame_bytes();
  for (const auto& [name, buffer, optional] : {std::tuple{"frames", &frames, false}, std::tuple{"next_frames", &next_frames, true},
                                               std::tuple{"appearance_frames", &appearance_frames, true}}) {
    if (buffer->size() != expected && !(optional && buffer->empty())) {
      hpn::internal::ThrowInvalidArgument("PixelSamples::Select", name,
                                          "holds " + std::to_string(buffer->size()) + " bytes, but " + std::to_string(size()) +
                                              " samples of " + std::to_string(frame_bytes()) + " bytes need " +
                                              std::to_string(expected) + ".");
    }
  }
  for (const int64_t i : indices) {
    if (i < 0 || i >= size()) {
      hpn::internal::ThrowInvalidArgument("PixelSamples::Select", "indices",
                                          "holds " + std::to_string(i) + ", outside [0, " + std::to_string(size()) + ").");
    }
  }
  PixelSamples out;
  out.image_size = image_size;
  const int n = static_cast<int>(indices.size());
  GatherFrames(frames, frame_bytes(), indices.data(), n, &out.frames);
  if (has_next_frames()) GatherFrames(next_frames, frame_bytes(), indices.data(), n, &out.next_frames);
  if (has_appearance_frames()) GatherFrames(appearance_frames, frame_bytes(), indices.data(), n, &out.appearance_frames);
  const bool with_states = states.cols() == size() && states.size() > 0;
  out.states.resize(with_states ? states.rows() : 0, with_states ? n : 0);
  out.joints.resize(joints.rows(), n);
  out.next_joints.resize(next_joints.rows(), n);
  out.actions.resize(actions.rows(), n);
  for (int i = 0; i < n; ++i) {
    if (with_states) out.states.col(i) = states.col(indices[i]);
    out.joints.col(i) = joints.col(indices[i]);
    out.next_joints.col(i) = next_joints.col(indices[i]);
    out.actions.col(i) = actions.col(indices[i]);
    out.episodes.push_back(episodes[indices[i]]);
    out.steps.push_back(steps[indices[i]]);
  }
  return out;
}

double MotionThreshold(const PixelSamples& samples, double quantile) {
  if (samples.size() < 1) hpn::internal::ThrowInvalidArgument("MotionThreshold", "samples", "is empty.");
  const Eigen::VectorXd motion = (samples.next_joints - samples.joints).colwise().norm();
  std::vector<double> sorted(motion.data(), motion.data() + motion.size());
  std::sort(sorted.begin(), sorted.end());
  return sorted[static_cast<size_t>(quantile * static_cast<double>(sorted.size() - 1))];
}

std::vector<int64_t> MovingSamples(const PixelSamples& samples, double threshold) {
  std::vector<int64_t> kept;
  for (int64_t i = 0; i < samples.size(); ++i) {
    const double motion = (samples.next_joints.col(i) - samples.joints.col(i)).norm();
    if (threshold > 0.0 ? motion >= threshold : motion > 0.0) kept.push_back(i);
  }
  return kept;
}

PixelSamples LoadPixelSamples(const Dataset& data, const ObservationReader& frames, const std::string& camera,
                              const std::vector<int>& episodes, int joints, bool next_frames) {
  constexpr const char* kWho = "LoadPixelSamples";
  if (joints < 1 || joints > data.metadata.state.size()) {
    hpn::internal::ThrowInvalidArgument(kWho, "joints", "is " + std::to_string(joints) + ", but the state has " +
                                                            std::to_string(data.metadata.state.size()) + " dimensions.");
  }
  const ObservationMetadata& o = frames.metadata().observations;
  if (o.image_height != o.image_width) {
    hpn::internal::ThrowInvalidArgument(kWho, "frames", "are " + std::to_string(o.image_height) + " x " +
                                                            std::to_string(o.image_width) + ", but pixel models take square frames.");
  }
  PixelSamples s;
  s.image_size = o.image_height;
  int64_t total = 0;
  for (int e : episodes) {
    if (e < 0 || e >= static_cast<int>(data.episodes.size()) || e >= frames.num_episodes()) {
      hpn::internal::ThrowInvalidArgument(kWho, "episodes", "names episode " + std::to_string(e) + ", but the dataset has " +
                                                                std::to_string(data.episodes.size()) + " and the frames' file " +
                                                                std::to_string(frames.num_episodes()) + ".");
    }
    total += data.episodes[e].num_transitions();
  }
  s.states.resize(data.metadata.state.size(), total);
  s.joints.resize(joints, total);
  s.next_joints.resize(joints, total);
  s.actions.resize(data.metadata.action.size(), total);
  s.frames.reserve(static_cast<size_t>(total) * s.frame_bytes());
  if (next_frames) s.next_frames.reserve(static_cast<size_t>(total) * s.frame_bytes());
  int64_t column = 0;
  for (int e : episodes) {
    const Episode& episode = data.episodes[e];
    const EpisodeFrames f = frames.Read(e, camera);
    if (f.num_frames() != episode.num_transitions() + 1) {
      hpn::internal::ThrowInvalidArgument(kWho, "frames", "of episode " + std::to_string(e) + " from " + camera + " are " +
                                                              std::to_string(f.num_frames()) + ", but the episode has " +
                                                              std::to_string(episode.num_transitions()) +
                                                              " transitions (are the dataset and the frames one file?).");
    }
    for (int64_t t = 0; t < episode.num_transitions(); ++t, ++column) {
      s.frames.insert(s.frames.end(), f.frame(t), f.frame(t) + f.frame_bytes());
      if (next_frames) s.next_frames.insert(s.next_frames.end(), f.frame(t + 1), f.frame(t + 1) + f.frame_bytes());
      s.states.col(column) = episode.states.col(t);
      s.joints.col(column) = episode.states.col(t).head(joints);
      s.next_joints.col(column) = episode.next_states.col(t).head(joints);
      s.actions.col(column) = episode.actions.col(t);
      s.episodes.push_back(e);
      s.steps.push_back(t);
    }
  }
  return s;
}

void PixelTraining::Validate() const {
  constexpr const char* kWho = "PixelTraining";
  hpn::internal::CheckInRange(kWho, "epochs", epochs, 1, 100000);
  hpn::internal::CheckInRange(kWho, "batch_size", batch_size, 2, 65536);
  hpn::internal::CheckPositive(kWho, "learning_rate", learning_rate);
  hpn::internal::CheckNonNegative(kWho, "hinge_weight", hinge_weight);
  hpn::internal::CheckNonNegative(kWho, "hinge_margin", hinge_margin);
  hpn::internal::CheckInRange(kWho, "motion_quantile", motion_quantile, 0.0, 0.95);
  hpn::internal::CheckNonNegative(kWho, "appearance_weight", appearance_weight);
}

nlohmann::json PixelTraining::ToJson() const {
  return {{"network", network.ToJson()},     {"epochs", epochs},
          {"batch_size", batch_size},         {"learning_rate", learning_rate},
          {"hinge_weight", hinge_weight},     {"hinge_margin", hinge_margin},
          {"motion_quantile", motion_quantile}, {"appearance_weight", appearance_weight},
          {"seed", seed},
          {"objective", "joint_primary"},     {"precision", "float32"}};
}

namespace {

// Standardised joints (joints x N) back in the model's data units.
Eigen::MatrixXd InUnits(const PixelModel& m, const Eigen::MatrixXf& standardised) {
  return ((standardised.array().colwise() * m.joint_scale.array()).colwise() + m.joint_mean.array()).matrix().cast<double>();
}

}  // namespace

void PixelModel::Predict(const PixelSamples& samples, const Eigen::MatrixXd& actions, Eigen::MatrixXd* joints,
                         Eigen::MatrixXd* next_joints, const std::vector<uint8_t>* frames) const {
  const std::vector<Eigen::MatrixXf> a =
      pixel_batches::StandardisedSteps("PixelModel::Predict", {actions}, samples.size(), action_mean, action_scale);
  const Eigen::MatrixXf z = Encode(samples, frames).cast<float>();
  PixelNetworkWorkspace ws;
  network.Heads(z, a[0], &ws);
  *joints = InUnits(*this, ws.joints);
  *next_joints = InUnits(*this, ws.next_joints);
}

Eigen::MatrixXd PixelModel::Encode(const PixelSamples& samples, const std::vector<uint8_t>* frames) const {
  return pixel_batches::EncodeFrames("PixelModel::Encode", network, frames != nullptr ? *frames : samples.frames,
                                     samples.size(), samples.image_size);
}

Eigen::MatrixXd PixelModel::PredictAfter(const PixelSamples& samples, const std::vector<Eigen::MatrixXd>& action_steps,
                                         const std::vector<uint8_t>* frames) const {
  const std::vector<Eigen::MatrixXf> a =
      pixel_batches::StandardisedSteps("PixelModel::PredictAfter", action_steps, samples.size(), action_mean, action_scale);
  const Eigen::MatrixXf z = Encode(samples, frames).cast<float>();
  PixelNetworkWorkspace ws;
  Eigen::MatrixXf j;
  for (const Eigen::MatrixXf& step : a) {
    network.Heads(z, step, &ws);
    if (j.size() == 0) j = ws.joints;
    j += ws.next_joints - ws.joints;  // delta(z, a_{t+k})
  }
  return InUnits(*this, j);
}

namespace {

// The training loop every regime shares: minibatch Adam on `train` (already filtered and
// standardised with model's statistics) for `epochs`, or for exactly `max_steps` steps
// when it is positive, from model->network as it is. With freeze_encoder_and_probe, only
// delta is stepped and Enc's backward pass is skipped. Errors name `who`.
void RunPixelTraining(const char* who, PixelModel* model, const PixelSamples& train, const PixelTraining& training,
                      bool freeze_encoder_and_probe, int64_t max_steps,
                      const std::function<void(int epoch, double loss)>& progress) {
  const char* kWho = who;
  const PixelNetworkSpec& spec = model->network.spec();
  if (train.joints.rows() != spec.joints || train.actions.rows() != spec.actions) {
    hpn::internal::ThrowInvalidArgument(kWho, "train", "has " + std::to_string(train.joints.rows()) + " joints and " +
                                                           std::to_string(train.actions.rows()) + " action dimensions; the model takes " +
                                                           std::to_string(spec.joints) + " and " + std::to_string(spec.actions) + ".");
  }
  const Eigen::MatrixXf j = Standardise(train.joints, model->joint_mean, model->joint_scale);
  const Eigen::MatrixXf jn = Standardise(train.next_joints, model->joint_mean, model->joint_scale);
  const Eigen::MatrixXf a = Standardise(train.actions, model->action_mean, model->action_scale);
  // The appearance term moves Enc only: a frozen encoder skips it.
  const bool appearance_term = training.appearance_weight > 0.0 && !freeze_encoder_and_probe;
  if (appearance_term && train.appearance_frames.size() != train.frames.size()) {
    hpn::internal::ThrowInvalidArgument(kWho, "train", "has no appearance_frames (the states rendered again under a redrawn c), "
                                                       "which appearance_weight > 0 needs: render them, or set it to 0.");
  }
  // Own streams for the minibatch order and the hinge's shuffles, so turning the hinge
  // off leaves the minibatches as they were (stream 0 initialised the network).
  std::mt19937_64 order_rng(DeriveSeed(training.seed, 1)), hinge_rng(DeriveSeed(training.seed, 2));
  PixelNetwork& net = model->network;
  PixelNetwork::Gradients g = net.ZeroGradients();
  PixelNetworkWorkspace ws, shuffled_ws, appearance_ws;
  std::vector<uint8_t> batch_frames, batch_appearance_frames;
  std::vector<int64_t> order(train.size());
  std::iota(order.begin(), order.end(), 0);
  const int64_t batches = (train.size() + training.batch_size - 1) / training.batch_size;
  const int64_t total_steps = max_steps > 0 ? max_steps : batches * training.epochs;
  TrainOptions adam_options;  // Adam's betas and epsilon as every hpn training loop; cosine decay to 5%
  adam_options.learning_rate = training.learning_rate;
  adam_options.final_learning_rate_fraction = 0.05;
  std::vector<int64_t> part_sizes;
  for (int p = 0; p < kNumPixelParts; ++p) part_sizes.push_back(net.parameters(static_cast<PixelPart>(p)).size());
  BasicAdam<float> adam(adam_options, part_sizes, total_steps);
  std::vector<BasicAdam<float>::Block> steps;  // a frozen encoder and probe leave only Delta to move
  for (int p = 0; p < kNumPixelParts; ++p) {
    const auto part = static_cast<PixelPart>(p);
    steps.push_back({&g[p], freeze_encoder_and_probe && part != PixelPart::kDelta ? nullptr : &net.parameters(part)});
  }
  for (int epoch = 1; adam.steps_taken() < total_steps; ++epoch) {
    Shuffle(order, order_rng);
    double epoch_loss = 0.0;
    int64_t seen = 0;
    for (int64_t first = 0; first < train.size() && adam.steps_taken() < total_steps; first += training.batch_size) {
      const int count = static_cast<int>(std::min<int64_t>(training.batch_size, train.size() - first));
      const int64_t* ids = order.data() + first;
      GatherFrames(train.frames, train.frame_bytes(), ids, count, &batch_frames);
      Eigen::MatrixXf bj(j.rows(), count), bjn(jn.rows(), count), ba(a.rows(), count);
      for (int i = 0; i < count; ++i) {
        bj.col(i) = j.col(ids[i]);
        bjn.col(i) = jn.col(ids[i]);
        ba.col(i) = a.col(ids[i]);
      }
      net.Forward(batch_frames.data(), ba, count, &ws);
      const Eigen::MatrixXf r_now = ws.joints - bj, r_next = ws.next_joints - bjn;
      const float inv = 1.0f / static_cast<float>(count);
      Eigen::MatrixXf d_joints = 2.0f * inv * r_now, d_next = 2.0f * inv * r_next;
      double loss = (r_now.squaredNorm() + r_next.squaredNorm()) * inv;
      for (auto& v : g) v.setZero();
      ws.d_latent.setZero(net.spec().latent, count);
      if (training.hinge_weight > 0.0 && count > 1) {
        // The wrong-action hinge: the same frames with the minibatch's actions permuted
        // must predict the next joints worse, by the margin. A shuffled order shifted by
        // one is a derangement: every transition gets another's action.
        std::vector<int64_t> order_of(count);
        std::iota(order_of.begin(), order_of.end(), 0);
        Shuffle(order_of, hinge_rng);
        Eigen::MatrixXf shuffled(ba.rows(), count);
        for (int i = 0; i < count; ++i) shuffled.col(order_of[i]) = ba.col(order_of[(i + 1) % count]);
        net.Heads(ws.latent(), shuffled, &shuffled_ws);
        const Eigen::MatrixXf r_shuffled = shuffled_ws.next_joints - bjn;
        const Eigen::VectorXf e_true = r_next.colwise().squaredNorm(), e_shuffled = r_shuffled.colwise().squaredNorm();
        Eigen::MatrixXf d_shuffled = Eigen::MatrixXf::Zero(r_shuffled.rows(), count);
        const float w = static_cast<float>(training.hinge_weight);
        for (int i = 0; i < count; ++i) {
          const float h = static_cast<float>(training.hinge_margin) - (e_shuffled[i] - e_true[i]);
          if (h <= 0.0f) continue;
          loss += training.hinge_weight * h * inv;
          d_next.col(i) += 2.0f * w * inv * r_next.col(i);
          d_shuffled.col(i) = -2.0f * w * inv * r_shuffled.col(i);
        }
        net.BackwardHeads(Eigen::MatrixXf::Zero(r_now.rows(), count), d_shuffled, &shuffled_ws, &g, &ws.d_latent);
      }
      net.BackwardHeads(d_joints, d_next, &ws, &g, &ws.d_latent);
      if (appearance_term) {
        // Enc(o) and Enc(o~) of one state pulled together; both encoder passes get the gradient.
        GatherFrames(train.appearance_frames, train.frame_bytes(), ids, count, &batch_appearance_frames);
        net.Encode(batch_appearance_frames.data(), count, &appearance_ws);
        const Eigen::MatrixXf r_appearance = ws.latent() - appearance_ws.latent();
        const float w = static_cast<float>(training.appearance_weight);
        loss += training.appearance_weight * r_appearance.squaredNorm() * inv;
        ws.d_latent += 2.0f * w * inv * r_appearance;
        net.BackwardEncoder(-2.0f * w * inv * r_appearance, &appearance_ws, &g);
      }
      if (!freeze_encoder_and_probe) net.BackwardEncoder(ws.d_latent, &ws, &g);
      adam.Step(steps);
      epoch_loss += loss * count;
      seen += count;
    }
    epoch_loss /= static_cast<double>(seen);
    if (!std::isfinite(epoch_loss)) {
      hpn::internal::ThrowDomainError(kWho, "loss", "is " + hpn::internal::FormatValue(epoch_loss) + " at epoch " +
                                                        std::to_string(epoch) + ": training diverged (lower the learning rate).");
    }
    model->train_loss.push_back(epoch_loss);
    if (progress) progress(epoch, epoch_loss);
  }
}

// A new model for `all` (filtered by training.motion_quantile, standardised on what the
// filter keeps, initialised from the seed's stream 0) and, in *train, what it learns from.
PixelModel NewPixelModel(const char* who, const PixelSamples& all, const PixelTraining& training, PixelSamples* train) {
  training.Validate();
  PixelModel model;
  *train = pixel_batches::MovingTrainingSamples(who, all, training.motion_quantile, &model.motion_threshold);
  model.training = training;
  model.training.network.image_size = train->image_size;
  model.training.network.joints = static_cast<int>(train->joints.rows());
  model.training.network.actions = static_cast<int>(train->actions.rows());
  model.num_train_samples = train->size();
  Standardisation(train->joints, &model.joint_mean, &model.joint_scale);
  Standardisation(train->actions, &model.action_mean, &model.action_scale);
  std::mt19937_64 init(DeriveSeed(training.seed, 0));
  model.network = PixelNetwork(model.training.network, init);
  return model;
}

}  // namespace

PixelModel TrainPixelModel(const PixelSamples& all, const PixelTraining& training,
                           const std::function<void(int epoch, double loss)>& progress) {
  PixelSamples train;
  PixelModel model = NewPixelModel("TrainPixelModel", all, training, &train);
  RunPixelTraining("TrainPixelModel", &model, train, model.training, /*freeze_encoder_and_probe=*/false, 0, progress);
  return model;
}

void PixelAdaptation::Validate() const {
  constexpr const char* kWho = "PixelAdaptation";
  if (regime == AdaptationRegime::kClone) {
    hpn::internal::ThrowInvalidArgument(kWho, "regime", "is clone; pixel adaptation takes freeze, finetune or scratch.");
  }
  hpn::internal::CheckInRange(kWho, "steps", steps, 1, 100000);
  hpn::internal::CheckInRange(kWho, "batch_size", batch_size, 2, 65536);
  hpn::internal::CheckPositive(kWho, "learning_rate", learning_rate);
}

nlohmann::json PixelAdaptation::ToJson() const {
  return {{"regime", ToString(regime)}, {"steps", steps}, {"batch_size", batch_size},
          {"learning_rate", learning_rate}, {"seed", seed}};
}

PixelModel AdaptPixelModel(const PixelModel& pretrained, const PixelSamples& shots, const PixelAdaptation& adaptation) {
  constexpr const char* kWho = "AdaptPixelModel";
  adaptation.Validate();
  if (shots.size() < 2) hpn::internal::ThrowInvalidArgument(kWho, "shots", "needs at least two transitions.");
  if (shots.image_size != pretrained.network.spec().image_size) {
    hpn::internal::ThrowInvalidArgument(kWho, "shots", "are " + std::to_string(shots.image_size) + " px, but the model takes " +
                                                           std::to_string(pretrained.network.spec().image_size) + " px frames.");
  }
  PixelTraining training = pretrained.training;
  training.batch_size = adaptation.batch_size;
  training.learning_rate = adaptation.learning_rate;
  training.seed = adaptation.seed;
  training.motion_quantile = 0.0;  // the shots are what the caller chose (0 keeps every one that moves)
  // Recorded shots rarely come with second renders: the appearance term adapts only with them.
  if (!shots.has_appearance_frames()) training.appearance_weight = 0.0;
  if (adaptation.regime == AdaptationRegime::kScratch) {
    PixelSamples train;
    PixelModel model = NewPixelModel(kWho, shots, training, &train);
    RunPixelTraining(kWho, &model, train, model.training, false, adaptation.steps, {});
    return model;
  }
  pixel_batches::CheckSamplesFinite(kWho, shots);
  PixelModel model = pretrained;
  model.training = training;
  model.train_loss.clear();
  model.num_train_samples = shots.size();
  RunPixelTraining(kWho, &model, shots, training, adaptation.regime == AdaptationRegime::kFreeze, adaptation.steps, {});
  return model;
}

double NextJointMse(const PixelModel& model, const PixelSamples& samples, const Eigen::MatrixXd& actions,
                    const std::vector<uint8_t>* frames) {
  Eigen::MatrixXd joints, next_joints;
  model.Predict(samples, actions, &joints, &next_joints, frames);
  return (next_joints - samples.next_joints).colwise().squaredNorm().mean();
}

}  // namespace hpn::models
