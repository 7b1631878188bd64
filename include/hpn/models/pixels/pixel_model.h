// hpn/models/pixels/pixel_model.h: the joint-primary pixel model of docs/method.md §7 --
// PixelNetwork trained to read the robot's joints from a frame and to predict the next
// joints from the frame and the action -- and the transitions it learns from.
//
// Objective (per transition, in standardised joint units):
//
//   |probe(z) - j|^2 + |j_hat' - j'|^2
//     + hinge_weight * max(0, hinge_margin - (|j_hat'_shuffled - j'|^2 - |j_hat' - j'|^2))
//     + appearance_weight * |Enc(o_t) - Enc(o~_t)|^2
//
// with z = Enc(o_t), j_hat' = probe(z) + delta(z, a), and j_hat'_shuffled the same with
// the actions of the minibatch permuted (a derangement: no transition keeps its own).
// o~_t is the same state rendered under another draw of the nuisance c (the
// appearance-consistency term, off by default: it needs those second renders).
// Only the transitions MovingSamples keeps at the motion_quantile-th quantile are
// trained on, so idle frames do not dominate. Errors are reported in the data's units (rad^2 summed over the joints).
//
//   hpn::models::PixelSamples train = hpn::models::LoadPixelSamples(data, frames, "cam0", episodes);
//   hpn::models::PixelModel model = hpn::models::TrainPixelModel(train, training);
//   double mse = hpn::models::NextJointMse(model, test, test.actions);
#ifndef HPN_MODELS_PIXEL_MODEL_H_
#define HPN_MODELS_PIXEL_MODEL_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/pixels/pixel_network.h"
#include "hpn/observations.h"

namespace hpn::models {

// Transitions with the frame o_t of one camera beside j, a, j'.
struct PixelSamples {
  int image_size = 0;
  std::vector<uint8_t> frames;       // o_t of sample i at i x frame_bytes()
  std::vector<uint8_t> next_frames;  // o_{t+1}, the same layout; empty unless loaded with them
  // o~_t: the same state under a redrawn c, the same layout; empty unless rendered
  // (RenderUnderDrawnNuisance), needed only by the appearance-consistency term.
  std::vector<uint8_t> appearance_frames;
  Eigen::MatrixXd states;            // S x N: the whole state z (what the scene renders); empty unless loaded
  Eigen::MatrixXd joints;            // J x N: the state's joint coordinates, its first J rows
  Eigen::MatrixXd next_joints;       // J x N
  Eigen::MatrixXd actions;           // A x N
  std::vector<int> episodes;         // dataset episode index of each sample
  std::vector<int64_t> steps;        // t within its episode

  int64_t size() const { return joints.cols(); }
  size_t frame_bytes() const { return static_cast<size_t>(image_size) * image_size * 3; }
  const uint8_t* frame(int64_t i) const { return frames.data() + i * frame_bytes(); }
  bool has_next_frames() const { return !next_frames.empty(); }
  bool has_appearance_frames() const { return !appearance_frames.empty(); }
  // The samples at `indices`, in that order. Throws std::invalid_argument for an index
  // out of range or a frame buffer that is not one frame per sample (next_frames and
  // appearance_frames may be empty).
  PixelSamples Select(const std::vector<int64_t>& indices) const;
};

// The motion filter: the |j' - j| at the `quantile`-th quantile of the samples, and the
// samples that move more than it (at or above it, but strictly above when it is 0, so
// idle transitions never pass).
double MotionThreshold(const PixelSamples& samples, double quantile);
std::vector<int64_t> MovingSamples(const PixelSamples& samples, double threshold);

// Every transition of `episodes` (indices into data.episodes) with camera `camera`'s
// frames; the joints are the state's first `joints` dimensions (arm7's whole z, the
// stack world's joint angles). With next_frames, o_{t+1} too (the latent baselines
// learn from it). Reads one episode's frames at a time. Throws std::invalid_argument
// for an episode index, camera or frame count that does not match, or non-square frames.
PixelSamples LoadPixelSamples(const Dataset& data, const ObservationReader& frames, const std::string& camera,
                              const std::vector<int>& episodes, int joints = 7, bool next_frames = false);

struct PixelTraining {
  PixelNetworkSpec network;      // joints, actions and image_size are set from the data
  int epochs = 30;
  int batch_size = 64;
  double learning_rate = 1e-3;
  double hinge_weight = 0.1;     // the wrong-action hinge (0: off)
  double hinge_margin = 0.5;     // in standardised joint units, squared
  double motion_quantile = 0.5;  // keep transitions with |j' - j| at or above this quantile (0: all)
  double appearance_weight = 0.0;  // the appearance-consistency term on Enc (0: off; needs appearance_frames)
  uint64_t seed = 0;             // initialisation, minibatch order and shuffles

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct PixelModel {
  PixelNetwork network;
  PixelTraining training;
  // Standardisation: x_std = (x - mean) / scale, per dimension, from the training samples.
  Eigen::VectorXf joint_mean, joint_scale, action_mean, action_scale;
  std::vector<double> train_loss;  // per epoch
  int64_t num_train_samples = 0;   // after the motion filter
  double motion_threshold = 0.0;   // |j' - j| the filter kept at or above (the data's units)

  // Current and next joints predicted from samples' frames o_t with `actions` (A x N; the
  // samples' own, shuffled ones, ...), in the data's units. `frames` overrides the
  // samples' frames when not null (the same layout: an appearance intervention). Every
  // prediction throws std::invalid_argument for frames of another size than the model's
  // or not one per sample, and for actions of the wrong size or not finite.
  void Predict(const PixelSamples& samples, const Eigen::MatrixXd& actions, Eigen::MatrixXd* joints,
               Eigen::MatrixXd* next_joints, const std::vector<uint8_t>* frames = nullptr) const;
  // z = Enc(o) of the samples' frames or `frames` (latent x N, float64).
  Eigen::MatrixXd Encode(const PixelSamples& samples, const std::vector<uint8_t>* frames = nullptr) const;
  // The joints after H = action_steps.size() steps (each A x N: a_t, a_{t+1}, ...) with
  // Enc(o_t) held fixed while delta is unrolled, as the paper does:
  // j_hat_{t+H} = probe(z) + sum_k delta(z, a_{t+k}). H = 1 is Predict's next joints.
  Eigen::MatrixXd PredictAfter(const PixelSamples& samples, const std::vector<Eigen::MatrixXd>& action_steps,
                               const std::vector<uint8_t>* frames = nullptr) const;
};

// Trains the joint-primary model on `train` (image_size from the samples). `progress` is
// called after each epoch with the epoch and its mean loss. Throws std::invalid_argument
// for fewer than two moving samples, bad options or an appearance_weight without the
// samples' appearance_frames, std::domain_error for NaN / Inf in
// the joints or actions and for a loss that diverges.
PixelModel TrainPixelModel(const PixelSamples& train, const PixelTraining& training,
                           const std::function<void(int epoch, double loss)>& progress = {});

// Low-shot adaptation of a trained model to N transitions (docs/method.md §7): the
// regimes of hpn's adaptation protocol, on the pixel network's parts --
//   freeze     Enc and probe held at the pretrained values, delta trained from its pretrained values
//   finetune   every part trained from the pretrained values
//   scratch    a new model trained on the N transitions alone (TrainPixelModel)
// for a fixed number of Adam steps whatever N (small N would otherwise get few).
struct PixelAdaptation {
  AdaptationRegime regime = AdaptationRegime::kFreeze;  // freeze, finetune or scratch
  int steps = 300;
  int batch_size = 64;
  double learning_rate = 1e-3;
  uint64_t seed = 0;

  void Validate() const;
  nlohmann::json ToJson() const;
};

// Adapts `pretrained` to `shots` (every transition is trained on: select them first; the
// pretrained standardisation is kept except under scratch). Throws std::invalid_argument
// for fewer than two shots, another image size or bad options.
PixelModel AdaptPixelModel(const PixelModel& pretrained, const PixelSamples& shots, const PixelAdaptation& adaptation);

// Mean over samples of |j_hat' - j'|^2 (summed over joints, the data's units) with
// `actions`, from the samples' frames or `frames`.
double NextJointMse(const PixelModel& model, const PixelSamples& samples, const Eigen::MatrixXd& actions,
                    const std::vector<uint8_t>* frames = nullptr);

}  // namespace hpn::models

#endif  // HPN_MODELS_PIXEL_MODEL_H_
