#include "hpn/models/pixels/pixel_baselines.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/models/networks/regression_objective.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/rng.h"
#include "pixel_batches.h"

namespace hpn::models {

namespace {

// Enc's parts, the ones latent_only trains.
constexpr PixelPart kEncoderParts[] = {PixelPart::kConv1, PixelPart::kConv2, PixelPart::kConv3, PixelPart::kFc};

// Mean over the latent's dimensions of their standard deviation over the samples.
double LatentSpread(const Eigen::MatrixXd& z) {
  return ((z.colwise() - z.rowwise().mean()).array().square().rowwise().mean()).sqrt().mean();
}

// The participation ratio (tr C)^2 / tr(C^2) of the covariance C of z's columns.
double EffectiveDimensions(const Eigen::MatrixXd& z) {
  const Eigen::MatrixXd centred = z.colwise() - z.rowwise().mean();
  const Eigen::MatrixXd c = centred * centred.transpose() / static_cast<double>(z.cols());
  const double norm2 = c.squaredNorm();
  return norm2 > 0.0 ? c.trace() * c.trace() / norm2 : 0.0;
}

}  // namespace

void PixelBaselineTraining::Validate() const {
  constexpr const char* kWho = "PixelBaselineTraining";
  hpn::internal::CheckInRange(kWho, "transition_hidden", transition_hidden, 1, 65536);
  hpn::internal::CheckInRange(kWho, "probe_hidden", probe_hidden, 1, 65536);
  hpn::internal::CheckInRange(kWho, "epochs", epochs, 1, 100000);
  hpn::internal::CheckInRange(kWho, "batch_size", batch_size, 2, 65536);
  hpn::internal::CheckPositive(kWho, "learning_rate", learning_rate);
  hpn::internal::CheckInRange(kWho, "motion_quantile", motion_quantile, 0.0, 0.95);
  hpn::internal::CheckInRange(kWho, "probe_epochs", probe_epochs, 1, 100000);
}

nlohmann::json PixelBaselineTraining::ToJson() const {
  nlohmann::json net = network.ToJson();
  net.erase("probe_hidden");  // the joint-primary heads are not part of a baseline
  net.erase("delta_hidden");
  return {{"objective", ToString(kind)},       {"network", net},
          {"transition_hidden", transition_hidden}, {"probe_hidden", probe_hidden},
          {"epochs", epochs},                  {"batch_size", batch_size},
          {"learning_rate", learning_rate},    {"motion_quantile", motion_quantile},
          {"probe_epochs", probe_epochs},      {"seed", seed},
          {"encoder", kind == PixelBaseline::kEntangled ? "frozen at its random initialisation"
                                                         : "trained on latent consistency alone"},
          {"readout", "probe(z + T(z, a)), the probe fitted on Enc(o) of the training frames against j"},
          {"precision", "float32 (Enc, T), float64 (probe)"}};
}

Eigen::MatrixXd PixelBaselineModel::Encode(const PixelSamples& samples, const std::vector<uint8_t>* frames) const {
  return pixel_batches::EncodeFrames("PixelBaselineModel::Encode", encoder, frames != nullptr ? *frames : samples.frames,
                                     samples.size(), samples.image_size);
}

Eigen::MatrixXd PixelBaselineModel::PredictLatentAfter(const PixelSamples& samples,
                                                       const std::vector<Eigen::MatrixXd>& action_steps,
                                                       const std::vector<uint8_t>* frames) const {
  constexpr const char* kWho = "PixelBaselineModel::PredictLatentAfter";
  const std::vector<Eigen::MatrixXf> a =
      pixel_batches::StandardisedSteps(kWho, action_steps, samples.size(), action_mean, action_scale);
  const int latent = encoder.spec().latent;
  Eigen::MatrixXf z = Encode(samples, frames).cast<float>();
  Eigen::MatrixXf input(latent + action_mean.size(), z.cols());
  MlpWorkspace<float> ws;
  for (const Eigen::MatrixXf& step : a) {
    input.topRows(latent) = z;
    input.bottomRows(action_mean.size()) = step;
    transition.ForwardBatch(input, &ws);
    z += ws.output();
  }
  return z.cast<double>();
}

Eigen::MatrixXd PixelBaselineModel::PredictAfter(const PixelSamples& samples,
                                                 const std::vector<Eigen::MatrixXd>& action_steps,
                                                 const std::vector<uint8_t>* frames) const {
  return probe.PredictBatch(PredictLatentAfter(samples, action_steps, frames));
}

PixelBaselineModel TrainPixelBaseline(const PixelSamples& all, const PixelBaselineTraining& training,
                                      const std::function<void(int epoch, double loss)>& progress) {
  constexpr const char* kWho = "TrainPixelBaseline";
  training.Validate();
  if (!all.has_next_frames()) {
    hpn::internal::ThrowInvalidArgument(kWho, "train", "holds no next frames o_{t+1} (load it with next_frames = true).");
  }
  PixelBaselineModel model;
  const PixelSamples train = pixel_batches::MovingTrainingSamples(kWho, all, training.motion_quantile, &model.motion_threshold);
  model.training = training;
  model.training.network.image_size = train.image_size;
  model.training.network.joints = static_cast<int>(train.joints.rows());
  model.training.network.actions = static_cast<int>(train.actions.rows());
  model.num_train_samples = train.size();
  pixel_batches::Standardisation(train.actions, &model.action_mean, &model.action_scale);
  const Eigen::MatrixXf a = pixel_batches::Standardise(train.actions, model.action_mean, model.action_scale);
  const int latent = model.training.network.latent;
  const int actions = static_cast<int>(a.rows());

  std::mt19937_64 init(DeriveSeed(training.seed, 0)), order_rng(DeriveSeed(training.seed, 1));
  model.encoder = PixelNetwork(model.training.network, init);
  model.transition = Mlp<float>({{latent + actions, training.transition_hidden, latent}, Activation::kRelu}, init);
  PixelNetwork& enc = model.encoder;
  const bool train_encoder = training.kind == PixelBaseline::kLatentOnly;

  PixelNetwork::Gradients g = enc.ZeroGradients();
  Eigen::VectorXf g_transition(model.transition.num_parameters());
  PixelNetworkWorkspace now, next;
  MlpWorkspace<float> tws;
  Eigen::MatrixXf input, d_input, target;
  // A frozen encoder's features are fixed: computed once, not per epoch.
  Eigen::MatrixXf frozen_now, frozen_next;
  {
    const Eigen::MatrixXd z0 = model.Encode(train);
    model.initial_latent_spread = LatentSpread(z0);
    model.initial_latent_effective_dims = EffectiveDimensions(z0);
    if (!train_encoder) {
      frozen_now = z0.cast<float>();
      frozen_next = pixel_batches::EncodeFrames(kWho, enc, train.next_frames, train.size(), train.image_size).cast<float>();
    }
  }
  std::vector<uint8_t> batch_frames, batch_next;
  std::vector<int64_t> order(train.size());
  std::iota(order.begin(), order.end(), 0);
  const int64_t total_steps = (train.size() + training.batch_size - 1) / training.batch_size * training.epochs;
  TrainOptions adam_options;  // Adam's betas and epsilon as every hpn training loop; cosine decay to 5%
  adam_options.learning_rate = training.learning_rate;
  adam_options.final_learning_rate_fraction = 0.05;
  // Block 0 is T, then the encoder's parts; only the latent-only baseline moves the encoder.
  std::vector<int64_t> block_sizes = {model.transition.num_parameters()};
  std::vector<BasicAdam<float>::Block> steps = {{&g_transition, &model.transition.mutable_parameters()}};
  for (int p = 0; p < kNumPixelParts; ++p) {
    const auto part = static_cast<PixelPart>(p);
    block_sizes.push_back(enc.parameters(part).size());
    const bool moves = train_encoder && std::ranges::find(kEncoderParts, part) != std::end(kEncoderParts);
    steps.push_back({&g[p], moves ? &enc.parameters(part) : nullptr});
  }
  BasicAdam<float> adam(adam_options, block_sizes, total_steps);
  for (int epoch = 1; epoch <= training.epochs; ++epoch) {
    Shuffle(order, order_rng);
    double epoch_loss = 0.0;
    for (int64_t first = 0; first < train.size(); first += training.batch_size) {
      const int count = static_cast<int>(std::min<int64_t>(training.batch_size, train.size() - first));
      const int64_t* ids = order.data() + first;
      input.resize(latent + actions, count);
      target.resize(latent, count);
      if (train_encoder) {
        pixel_batches::GatherFrames(train.frames, train.frame_bytes(), ids, count, &batch_frames);
        pixel_batches::GatherFrames(train.next_frames, train.frame_bytes(), ids, count, &batch_next);
        enc.Encode(batch_frames.data(), count, &now);
        enc.Encode(batch_next.data(), count, &next);
        input.topRows(latent) = now.latent();
        target = next.latent();
      } else {
        for (int i = 0; i < count; ++i) {
          input.col(i).head(latent) = frozen_now.col(ids[i]);
          target.col(i) = frozen_next.col(ids[i]);
        }
      }
      for (int i = 0; i < count; ++i) input.col(i).tail(actions) = a.col(ids[i]);
      model.transition.ForwardBatch(input, &tws);
      // |z + T(z, a) - Enc(o')|^2, summed over the latent, mean over the batch.
      const Eigen::MatrixXf r = input.topRows(latent) + tws.output() - target;
      const float inv = 1.0f / static_cast<float>(count);
      const Eigen::MatrixXf d = 2.0f * inv * r;
      epoch_loss += static_cast<double>(r.squaredNorm());
      g_transition.setZero();
      model.transition.BackwardBatch(d, &tws, &g_transition, train_encoder ? &d_input : nullptr);
      if (train_encoder) {
        // Both sides move: d/dz of the residual is the identity plus T's input gradient,
        // and d/dz' is minus the identity. Nothing stops Enc from collapsing.
        for (auto& v : g) v.setZero();
        const Eigen::MatrixXf d_now = d + d_input.topRows(latent);
        enc.BackwardEncoder(d_now, &now, &g);
        enc.BackwardEncoder(-d, &next, &g);
      }
      adam.Step(steps);
    }
    epoch_loss /= static_cast<double>(train.size());
    if (!std::isfinite(epoch_loss)) {
      hpn::internal::ThrowDomainError(kWho, "loss", "is " + hpn::internal::FormatValue(epoch_loss) + " at epoch " +
                                                        std::to_string(epoch) + ": training diverged (lower the learning rate).");
    }
    model.train_loss.push_back(epoch_loss);
    if (progress) progress(epoch, epoch_loss);
  }

  // The joint probe, fitted with Enc frozen on the training frames.
  const Eigen::MatrixXd z = model.Encode(train);
  model.latent_spread = LatentSpread(z);
  model.latent_effective_dims = EffectiveDimensions(z);
  std::mt19937_64 probe_init(DeriveSeed(training.seed, 3));
  model.probe = RegressionNetwork({{latent, training.probe_hidden, static_cast<int>(train.joints.rows())}, Activation::kRelu},
                                  0, probe_init);
  TrainOptions probe_options;
  probe_options.epochs = training.probe_epochs;
  probe_options.seed = DeriveSeed(training.seed, 4);
  probe_options.precision = Precision::kFloat64;  // as the baselines' record says
  const Eigen::MatrixXd none;
  TrainRegression(&model.probe, z, train.joints, none, none, latent, {}, probe_options);
  model.probe_train_mse = (model.probe.PredictBatch(z) - train.joints).colwise().squaredNorm().mean();
  return model;
}

}  // namespace hpn::models
