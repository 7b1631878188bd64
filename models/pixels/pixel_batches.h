// models/pixels/pixel_batches.h (internal): what every pixel model's training shares -- frames
// gathered into a minibatch, per-dimension standardisation, the learning-rate schedule,
// frames encoded in chunks.
#ifndef HPN_MODELS_PIXEL_BATCHES_H_
#define HPN_MODELS_PIXEL_BATCHES_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hpn/internal/check.h"
#include "hpn/models/pixels/pixel_model.h"
#include "hpn/models/pixels/pixel_network.h"

namespace hpn::models::pixel_batches {

// The frames at `indices` of `source` (frame_bytes each), one after another, into *out.
inline void GatherFrames(const std::vector<uint8_t>& source, size_t frame_bytes, const int64_t* indices, int count,
                         std::vector<uint8_t>* out) {
  out->resize(static_cast<size_t>(count) * frame_bytes);
  for (int i = 0; i < count; ++i) {
    std::copy_n(source.data() + indices[i] * frame_bytes, frame_bytes, out->data() + i * frame_bytes);
  }
}

// Per-row mean and standard deviation (population; a floor keeps constant rows usable).
inline void Standardisation(const Eigen::MatrixXd& x, Eigen::VectorXf* mean, Eigen::VectorXf* scale) {
  const Eigen::VectorXd m = x.rowwise().mean();
  const Eigen::VectorXd s = ((x.colwise() - m).array().square().rowwise().mean()).sqrt().max(1e-6);
  *mean = m.cast<float>();
  *scale = s.cast<float>();
}

inline Eigen::MatrixXf Standardise(const Eigen::MatrixXd& x, const Eigen::VectorXf& mean, const Eigen::VectorXf& scale) {
  return ((x.cast<float>().colwise() - mean).array().colwise() / scale.array()).matrix();
}

// Enc of n frames (frame_bytes each, one after another) in chunks: latent x n, float64.
// Throws std::invalid_argument (naming `who`) when `frames` does not hold n frames of
// the network's size.
inline Eigen::MatrixXd EncodeFrames(const char* who, const PixelNetwork& network, const std::vector<uint8_t>& frames,
                                    int64_t n, int image_size) {
  const size_t frame_bytes = static_cast<size_t>(image_size) * image_size * 3;
  if (image_size != network.spec().image_size || frames.size() != static_cast<size_t>(n) * frame_bytes) {
    hpn::internal::ThrowInvalidArgument(who, "frames", "must hold one " + std::to_string(network.spec().image_size) +
                                                           " px frame per sample.");
  }
  constexpr int kChunk = 256;
  Eigen::MatrixXd z(network.spec().latent, n);
  PixelNetworkWorkspace ws;
  for (int64_t first = 0; first < n; first += kChunk) {
    const int count = static_cast<int>(std::min<int64_t>(kChunk, n - first));
    network.Encode(frames.data() + first * frame_bytes, count, &ws);
    z.middleCols(first, count) = ws.latent().cast<double>();
  }
  return z;
}

// Each of `action_steps` (A x n, the model's `actions` rows) checked and standardised.
// Throws std::invalid_argument (naming `who`) for none, a wrong size or NaN / Inf.
inline std::vector<Eigen::MatrixXf> StandardisedSteps(const char* who, const std::vector<Eigen::MatrixXd>& action_steps,
                                                      int64_t n, const Eigen::VectorXf& mean, const Eigen::VectorXf& scale) {
  if (action_steps.empty()) hpn::internal::ThrowInvalidArgument(who, "action_steps", "is empty: give at least one step.");
  std::vector<Eigen::MatrixXf> out;
  for (const Eigen::MatrixXd& step : action_steps) {
    if (step.cols() != n || step.rows() != mean.size()) {
      hpn::internal::ThrowInvalidArgument(who, "action_steps", "holds a " + std::to_string(step.rows()) + " x " +
                                                                   std::to_string(step.cols()) + " step, expected " +
                                                                   std::to_string(mean.size()) + " x " + std::to_string(n) +
                                                                   " (actions x samples).");
    }
    hpn::internal::CheckAllFinite(who, "action_steps", step);
    out.push_back(Standardise(step, mean, scale));
  }
  return out;
}

// Throws std::domain_error (naming `who`) for NaN / Inf in a sample's joints, next
// joints or actions: the boundary every pixel trainer checks before its first step.
template <typename Samples>
void CheckSamplesFinite(const char* who, const Samples& s) {
  for (const auto& [name, values] : {std::pair{"joints", &s.joints}, std::pair{"next_joints", &s.next_joints},
                                     std::pair{"actions", &s.actions}}) {
    hpn::internal::CheckAllFinite(who, name, *values);
  }
}

// The transitions of `all` a trainer learns from: checked finite, at or above the
// `quantile`-th |j' - j| (its value into *threshold), at least two of them. Throws
// std::invalid_argument / std::domain_error naming `who`.
inline PixelSamples MovingTrainingSamples(const char* who, const PixelSamples& all, double quantile, double* threshold) {
  if (all.size() < 2) hpn::internal::ThrowInvalidArgument(who, "train", "needs at least two samples.");
  CheckSamplesFinite(who, all);
  *threshold = MotionThreshold(all, quantile);
  PixelSamples train = all.Select(MovingSamples(all, *threshold));
  if (train.size() < 2) {
    hpn::internal::ThrowInvalidArgument(who, "train", "has " + std::to_string(train.size()) +
                                                          " moving transitions after the motion filter; at least two are needed.");
  }
  return train;
}

}  // namespace hpn::models::pixel_batches

#endif  // HPN_MODELS_PIXEL_BATCHES_H_
