#include "hpn/models/pixels/rendered_observations.h"

#include <algorithm>
#include <random>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

// Streams: DeriveSeed(seed, episode) is an episode's; under it, stream 0 the scene's
// draw, 1 + k camera k's jitter, and kFrameStreams + t frame t's own streams (its scene
// draw with redraw_every_frame; under each camera's, frame t's noise pattern).
constexpr uint64_t kSceneStream = 0;
constexpr uint64_t kFrameStreams = uint64_t{1} << 32;  // above any camera's stream

}  // namespace

void RenderConfig::Validate() const {
  if (cameras.empty()) internal::ThrowInvalidArgument("RenderConfig", "cameras", "names no camera to render from.");
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (std::find(cameras.begin(), cameras.begin() + i, cameras[i]) != cameras.begin() + i) {
      internal::ThrowInvalidArgument("RenderConfig", "cameras", "names '" + cameras[i] + "' twice.");
    }
  }
  options.Validate();
  ranges.Validate();
}

nlohmann::json RenderConfig::ToJson() const {
  return {{"cameras", cameras},
          {"image_size", options.image_size},
          {"supersampling", options.supersampling},
          {"seed", seed},
          {"redraw_every_frame", redraw_every_frame},
          {"nuisance_ranges", ranges.ToJson()},
          {"frames", "frame t shows z_t; frame T shows next_states[T - 1]"}};
}

Nuisance FrameNuisance(const RenderConfig& config, const Nuisance& nominal, int episode_index, int camera_index,
                       int64_t frame) {
  uint64_t episode_seed = DeriveSeed(config.seed, static_cast<uint64_t>(episode_index));
  if (config.redraw_every_frame) episode_seed = DeriveSeed(episode_seed, kFrameStreams + static_cast<uint64_t>(frame));
  std::mt19937_64 scene_rng(DeriveSeed(episode_seed, kSceneStream));
  Nuisance c = config.ranges.Sample(scene_rng, nominal);
  // The camera's own jitter, from the camera's stream (the scene's draw stays shared).
  std::mt19937_64 camera_rng(DeriveSeed(episode_seed, 1 + static_cast<uint64_t>(camera_index)));
  const Nuisance jitter = config.ranges.Sample(camera_rng, nominal);
  c.camera_shift = jitter.camera_shift;
  c.camera_tilt = jitter.camera_tilt;
  std::mt19937_64 frame_rng(DeriveSeed(DeriveSeed(episode_seed, 1 + static_cast<uint64_t>(camera_index)),
                                       kFrameStreams + static_cast<uint64_t>(frame)));
  c.noise_seed = DrawNoiseSeed(frame_rng);
  return c;
}

EpisodeFrames RenderEpisode(ObservationModel& r, const Episode& episode, int episode_index, int camera_index,
                            const RenderConfig& config) {
  const int camera = r.CameraIndex(config.cameras.at(camera_index));
  // Frame t + 1 is rendered from states[t + 1]: the next observation of transition t only
  // if the episode is continuous (next_states[t] == states[t + 1]), as generated ones are.
  for (int64_t k = 0; k + 1 < episode.num_transitions(); ++k) {
    if (episode.next_states.col(k) != episode.states.col(k + 1)) {
      internal::ThrowInvalidArgument("RenderEpisode", "episode",
                                     "episode " + std::to_string(episode.episode_id) + " is not continuous at step " +
                                         std::to_string(k) + " (next_states[t] != states[t + 1]): its frames would "
                                         "not be one trajectory.");
    }
  }
  const int64_t t = episode.num_transitions();
  const int size = r.options().image_size;
  EpisodeFrames f;
  f.height = f.width = size;
  f.rgb.resize(static_cast<size_t>(t + 1) * size * size * 3);
  f.nuisance.resize(kNuisanceDim, t + 1);
  for (int64_t k = 0; k <= t; ++k) {
    const Nuisance c = FrameNuisance(config, r.nominal(), episode_index, camera_index, k);
    const Image o = r.Render(k < t ? Eigen::VectorXd(episode.states.col(k)) : Eigen::VectorXd(episode.next_states.col(t - 1)),
                             camera, c);
    std::copy(o.rgb.begin(), o.rgb.end(), f.rgb.begin() + k * f.frame_bytes());
    f.nuisance.col(k) = c.ToVector();
  }
  return f;
}

std::vector<uint8_t> RenderUnderDrawnNuisance(ObservationModel& r, const Eigen::MatrixXd& states, int camera,
                                              const NuisanceRanges& ranges, std::mt19937_64& rng) {
  const size_t frame_bytes = static_cast<size_t>(r.options().image_size) * r.options().image_size * 3;
  std::vector<uint8_t> frames(static_cast<size_t>(states.cols()) * frame_bytes);
  for (int64_t i = 0; i < states.cols(); ++i) {
    const Image o = r.Render(states.col(i), camera, ranges.Sample(rng, r.nominal()));
    std::copy(o.rgb.begin(), o.rgb.end(), frames.begin() + i * frame_bytes);
  }
  return frames;
}

ObservationMetadata ObservationMetadataFor(const RenderConfig& config) {
  ObservationMetadata o;
  o.cameras = config.cameras;
  o.image_height = o.image_width = config.options.image_size;
  o.nuisance_names = NuisanceNames();
  o.render_config_json = config.ToJson().dump();
  return o;
}

void WriteRenderedDataset(const Dataset& dataset, ObservationModel& r, const std::filesystem::path& path,
                          const RenderConfig& config, const std::function<void(int episodes_done)>& progress) {
  config.Validate();
  if (r.state_dim() != dataset.metadata.state.size()) {
    internal::ThrowInvalidArgument("WriteRenderedDataset", "r", "renders states of " + std::to_string(r.state_dim()) +
                                                                " values, but the dataset's have " +
                                                                std::to_string(dataset.metadata.state.size()) + ".");
  }
  for (const std::string& camera : config.cameras) r.CameraIndex(camera);  // unknown cameras fail before writing
  Dataset described = dataset;
  described.metadata.observations = ObservationMetadataFor(config);
  // The writer asks for each episode's frames as it writes it: one episode's are held.
  const FrameSource frames = [&](int episode_index, int camera_index) {
    EpisodeFrames f = RenderEpisode(r, dataset.episodes[episode_index], episode_index, camera_index, config);
    if (progress && camera_index + 1 == static_cast<int>(config.cameras.size())) progress(episode_index + 1);
    return f;
  };
  WriteHdf5Dataset(described, path, frames);
}

}  // namespace hpn::models
