// hpn/models/pixels/rendered_observations.h: a dataset's frames o_t = r(z_t, c_t), rendered and
// written beside its transitions (hpn/observations.h has the layout).
//
// c per frame, drawn from RenderConfig::ranges around the scene's nominal c, seeded by
// (seed, episode): the light and the floor, backdrop and robot colours, the blur and the
// noise level are drawn once per episode and shared by its cameras (one scene, several
// views); each camera's pose jitter is drawn once per episode and camera; the sensor
// noise pattern is new in every frame. So an episode looks alike throughout, episodes
// differ, and do(c) is a draw of another c. With redraw_every_frame, each frame draws
// all of c afresh (still shared by the cameras, but for their jitter).
//
//   hpn::models::RenderConfig config;             // cam0, cam1, 64 x 64
//   auto r = hpn::worlds::SceneOfDataset(dataset.metadata, config.options);
//   hpn::models::WriteRenderedDataset(dataset, *r, "arm7_pixels.h5", config);
#ifndef HPN_MODELS_RENDERED_OBSERVATIONS_H_
#define HPN_MODELS_RENDERED_OBSERVATIONS_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/pixels/nuisance.h"
#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/scene_renderer.h"
#include "hpn/observations.h"

namespace hpn::models {

// The render seed `hpn generate --render` derives from its --seed when --render-seed is
// not given: DeriveSeed(seed, kRenderSeedStream), a stream no world draw uses.
inline constexpr uint64_t kRenderSeedStream = 0x72656e646572ull;  // "render"

struct RenderConfig {
  std::vector<std::string> cameras = {"cam0", "cam1"};
  RenderOptions options;
  NuisanceRanges ranges;  // how far each episode's c strays from the scene's nominal c
  uint64_t seed = 0;      // the nuisance draws
  // false: one scene c per episode (and one jitter per camera); true: every frame draws
  // its own c, as a corpus with flickering light and moving cameras would.
  bool redraw_every_frame = false;

  // Throws std::invalid_argument for no camera or a camera named twice, and what
  // RenderOptions / NuisanceRanges throw.
  void Validate() const;
  nlohmann::json ToJson() const;
};

// c of frame `frame` of episode `episode_index` seen from config.cameras[camera_index].
Nuisance FrameNuisance(const RenderConfig& config, const Nuisance& nominal, int episode_index, int camera_index,
                       int64_t frame);

// The T + 1 frames of `episode` (z_0 .. z_{T-1}, then next_states[T - 1]) from one camera.
// Throws std::invalid_argument for an episode that is not continuous (next_states[t] !=
// states[t + 1]) or a camera the scene does not have.
EpisodeFrames RenderEpisode(ObservationModel& r, const Episode& episode, int episode_index, int camera_index,
                            const RenderConfig& config);

// The states (columns of `states`) rendered from camera `camera`, each under its own c
// drawn from `ranges` around the scene's nominal c: an appearance intervention do(c).
// Frames one after another, as EpisodeFrames::rgb.
std::vector<uint8_t> RenderUnderDrawnNuisance(ObservationModel& r, const Eigen::MatrixXd& states, int camera,
                                              const NuisanceRanges& ranges, std::mt19937_64& rng);

// What metadata.observations says of frames rendered under `config`.
ObservationMetadata ObservationMetadataFor(const RenderConfig& config);

// Writes `dataset` as HDF5 with its frames rendered by `r` (the scene of the dataset's
// world, made at config.options) under `config`, one episode at a time.
// `progress(done)` is called after each episode when given.
void WriteRenderedDataset(const Dataset& dataset, ObservationModel& r, const std::filesystem::path& path,
                          const RenderConfig& config, const std::function<void(int episodes_done)>& progress = {});

}  // namespace hpn::models

#endif  // HPN_MODELS_RENDERED_OBSERVATIONS_H_
