// hpn/models/pixels/pixel_baselines.h: the two pixel baselines of docs/method.md §7, which the
// joint-primary model (pixel_model.h) is measured against. Both learn dynamics in a
// latent space, z' ~ z + T(z, a) with z = Enc(o), and have no joint target:
//
//   latent_only  Enc and T trained together on |z + T(z, a) - Enc(o')|^2 (gradients
//                through both sides, no stop-gradient): nothing keeps Enc from
//                collapsing, and the paper's known failure is a representation that
//                barely depends on the action.
//   entangled    Enc frozen at its random initialisation (a fixed convolutional
//                feature space that keeps everything the pixels hold, appearance
//                included) and T trained to predict the next frame's features: the
//                next-observation predictor, in a frozen encoder's space.
//
// To read joints from either, a probe z -> j (an MLP between normalisers) is fitted
// afterwards on the training frames with Enc frozen, and the next joints are read as
// probe(z + T(z, a)): only T carries the action, so a T that ignores it gives a
// prediction that does too. (A readout fitted on z + T(z, a) against j' instead would
// learn the action's effect itself from T's features: a joint target by the back
// door.) An H-step prediction unrolls T from z, z_{k+1} = z_k + T(z_k, a_k), and reads
// z_H. The same motion filter as the
// joint-primary model picks the training transitions.
//
//   PixelBaselineModel m = TrainPixelBaseline(train, training);   // train loaded with next frames
//   Eigen::MatrixXd j_next = m.PredictAfter(test, {test.actions});
#ifndef HPN_MODELS_PIXEL_BASELINES_H_
#define HPN_MODELS_PIXEL_BASELINES_H_

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/models/networks/mlp.h"
#include "hpn/models/pixels/pixel_model.h"
#include "hpn/models/networks/regression_network.h"

namespace hpn::models {

enum class PixelBaseline { kLatentOnly, kEntangled };

HPN_ENUM_NAMES(PixelBaseline, ParsePixelBaseline, "baseline", {PixelBaseline::kLatentOnly, "latent_only"}, {PixelBaseline::kEntangled, "entangled"})

struct PixelBaselineTraining {
  PixelBaseline kind = PixelBaseline::kLatentOnly;
  PixelNetworkSpec network;       // Enc's shape (channels, latent); joints, actions and image_size from the data
  int transition_hidden = 128;    // T: [z; a] -> hidden -> z' - z (ReLU)
  int probe_hidden = 64;          // probe: z -> hidden -> j (ReLU)
  int epochs = 30;
  int batch_size = 64;
  double learning_rate = 1e-3;
  double motion_quantile = 0.5;   // as PixelTraining's
  int probe_epochs = 200;         // the probe's fit (hpn's MLP trainer)
  uint64_t seed = 0;

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct PixelBaselineModel {
  PixelBaselineTraining training;
  PixelNetwork encoder;        // only Enc (the convolutions and fc) is used
  Mlp<float> transition;       // T on [z; a_standardised]
  RegressionNetwork probe;     // z -> j in the data's units
  Eigen::VectorXf action_mean, action_scale;
  std::vector<double> train_loss;  // T's (and under latent_only Enc's) loss per epoch
  double probe_train_mse = 0.0;    // the probe's |probe(z) - j|^2 on its training frames (the data's units)
  double latent_spread = 0.0;      // mean per-dimension std of z over the training frames: ~0 when Enc collapsed
  double initial_latent_spread = 0.0;  // the same at Enc's initialisation (equal under entangled)
  // (tr C)^2 / tr(C^2) of z's covariance C over the training frames: how many directions
  // the latent uses, whatever its scale (a shrinking but faithful latent keeps it).
  double latent_effective_dims = 0.0;
  double initial_latent_effective_dims = 0.0;
  int64_t num_train_samples = 0;
  double motion_threshold = 0.0;

  // z = Enc(frames) for samples' frames or `frames` (latent x N, float64).
  Eigen::MatrixXd Encode(const PixelSamples& samples, const std::vector<uint8_t>* frames = nullptr) const;
  // The latent after H = action_steps.size() steps of T from Enc(o_t) (latent x N).
  Eigen::MatrixXd PredictLatentAfter(const PixelSamples& samples, const std::vector<Eigen::MatrixXd>& action_steps,
                                     const std::vector<uint8_t>* frames = nullptr) const;
  // The probe of that latent: the joints after H steps, in the data's units.
  Eigen::MatrixXd PredictAfter(const PixelSamples& samples, const std::vector<Eigen::MatrixXd>& action_steps,
                               const std::vector<uint8_t>* frames = nullptr) const;
};

// Trains a baseline on `train`, which must hold next frames (LoadPixelSamples with
// next_frames). `progress` is called after each epoch of T. Throws std::invalid_argument
// for missing next frames, fewer than two moving samples or bad options,
// std::domain_error for NaN / Inf in the data and for a loss that diverges.
PixelBaselineModel TrainPixelBaseline(const PixelSamples& train, const PixelBaselineTraining& training,
                                      const std::function<void(int epoch, double loss)>& progress = {});

}  // namespace hpn::models

#endif  // HPN_MODELS_PIXEL_BASELINES_H_
