#include "hpn/studies/pixel_physics.h"

#include <cstring>
#include <memory>
#include <mutex>
#include <random>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::studies {

namespace {

// FNV-1a over a state's bytes: the candidate's own seed for its nuisance draw.
uint64_t StateHash(const double* z, int n) {
  uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(z);
  for (size_t i = 0; i < sizeof(double) * static_cast<size_t>(n); ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

nlohmann::json PixelPhysicsOptions::ToJson() const {
  return {{"camera", camera}, {"ranges", ranges.ToJson()}, {"seed", seed},
          {"frames", "each candidate state rendered under c drawn from the ranges, seeded by the state's bytes"}};
}

densities::DiagonalGaussian FitPixelNoise(const models::PixelModel& model, const models::PixelSamples& train) {
  const models::PixelSamples moving = train.Select(models::MovingSamples(train, model.motion_threshold));
  if (moving.size() < 1) {
    hpn::internal::ThrowInvalidArgument("FitPixelNoise", "train", "has no transition that passes the model's motion filter.");
  }
  return densities::DiagonalGaussian::FitToResiduals(model.PredictAfter(moving, {moving.actions}) - moving.next_joints);
}

inference::PhysicsLogLikelihood MakePixelPhysicsLikelihood(const models::PixelModel& model, models::ObservationModel& renderer,
                                                const densities::DiagonalGaussian& noise, const PixelPhysicsOptions& options) {
  constexpr const char* kWho = "MakePixelPhysicsLikelihood";
  const int camera = renderer.CameraIndex(options.camera);
  const int joints = model.network.spec().joints;
  hpn::internal::CheckSizeMatch(kWho, "noise.dim()", noise.dim(), "model joints", joints);
  if (renderer.options().image_size != model.network.spec().image_size) {
    hpn::internal::ThrowInvalidArgument(kWho, "renderer", "draws " + std::to_string(renderer.options().image_size) +
                                                              " px frames, but the model takes " +
                                                              std::to_string(model.network.spec().image_size) + " px.");
  }
  auto lock = std::make_shared<std::mutex>();
  return [&model, &renderer, noise, options, camera, joints, lock](const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                                                                   const Eigen::MatrixXd& next_states) {
    // The scene renders the whole z; the model predicts its first `joints` rows.
    if (states.rows() < joints || next_states.rows() != states.rows()) {
      hpn::internal::ThrowInvalidArgument("pixel physics", "states",
                                          "have " + std::to_string(states.rows()) + " dimensions (next states " +
                                              std::to_string(next_states.rows()) + "), but the pixel model reads " +
                                              std::to_string(joints) + " joints from each.");
    }
    models::PixelSamples frames;
    frames.image_size = model.network.spec().image_size;
    frames.joints = states.topRows(joints);
    frames.frames.resize(static_cast<size_t>(states.cols()) * frames.frame_bytes());
    hpn::internal::CheckAllFinite("pixel physics", "states", states);
    hpn::internal::CheckAllFinite("pixel physics", "next_states", next_states);
    {
      // One renderer and its GL context: one caller at a time (the network is const and
      // thread-safe, so only the drawing waits).
      const std::lock_guard<std::mutex> guard(*lock);
      for (int64_t i = 0; i < states.cols(); ++i) {
        const Eigen::VectorXd z = states.col(i);
        std::mt19937_64 rng(DeriveSeed(options.seed, StateHash(z.data(), static_cast<int>(z.size()))));
        const models::Image o = renderer.Render(z, camera, options.ranges.Sample(rng, renderer.nominal()));
        std::memcpy(frames.frames.data() + i * frames.frame_bytes(), o.rgb.data(), frames.frame_bytes());
      }
    }
    const Eigen::MatrixXd predicted = model.PredictAfter(frames, {actions});
    const Eigen::ArrayXd m2 = noise.Mahalanobis2Block(predicted - next_states.topRows(joints)).array();
    return Eigen::VectorXd(noise.LogDensityOfMahalanobis2(m2));
  };
}

}  // namespace hpn::studies
