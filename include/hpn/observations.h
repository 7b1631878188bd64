// hpn/observations.h: rendered observations o_t beside a dataset's transitions
// (docs/method.md §7), stored in its HDF5 file and read one episode at a time.
//
// An episode of T transitions has T + 1 frames per camera: frame t shows z_t, and frame
// t + 1 shows z_{t+1} = next_states[t] -- the next observation o' of transition t. Each
// frame records the nuisance c it was rendered under (P values, named in the metadata).
// The layout, in the robomimic style (docs in hpn/dataset_io.h):
//
//   /data/demo_<i>/obs/<camera>_rgb        (T + 1, H, W, 3) uint8, one frame per chunk, gzip
//   /data/demo_<i>/obs/<camera>_nuisance   (T + 1, P) float64, attribute names (P strings)
//
// ReadDataset never reads the frames; an ObservationReader reads the frames of the
// episode and camera asked for, and nothing else:
//
//   hpn::ObservationReader frames("arm7_pixels.h5");
//   hpn::EpisodeFrames f = frames.Read(/*episode_index=*/0, "cam0");
//   const uint8_t* next = f.frame(1);   // o' of transition 0
#ifndef HPN_OBSERVATIONS_H_
#define HPN_OBSERVATIONS_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hpn/dataset.h"

namespace hpn {

// The frames of one episode from one camera.
struct EpisodeFrames {
  int height = 0;
  int width = 0;
  std::vector<uint8_t> rgb;   // num_frames x height x width x 3, row-major, top row first
  Eigen::MatrixXd nuisance;   // P x num_frames: c of frame t in column t

  int64_t num_frames() const { return nuisance.cols(); }
  size_t frame_bytes() const { return static_cast<size_t>(height) * width * 3; }
  const uint8_t* frame(int64_t t) const { return rgb.data() + t * frame_bytes(); }
};

// Renders (or fetches) the frames of episode `episode_index` from camera `camera_index`
// (an index into metadata.observations.cameras); called once per episode and camera
// while a file is written, so only one episode's frames are ever held.
using FrameSource = std::function<EpisodeFrames(int episode_index, int camera_index)>;

// Reads the frames of a dataset file one episode and camera at a time. The file stays
// open for the reader's lifetime. Throws DatasetError (naming the file, field, episode)
// for a file without observations, a wrong dtype or shape, a truncated or corrupted
// chunk, and NaN / Inf in c.
class ObservationReader {
 public:
  explicit ObservationReader(const std::filesystem::path& path);
  ~ObservationReader();
  ObservationReader(const ObservationReader&) = delete;
  ObservationReader& operator=(const ObservationReader&) = delete;

  // The file's metadata (as ReadDataset gives it) and its episodes' lengths.
  const DatasetMetadata& metadata() const;
  int num_episodes() const;
  int64_t num_transitions(int episode_index) const;
  // Throws std::invalid_argument for an episode index or camera the file does not hold.
  EpisodeFrames Read(int episode_index, std::string_view camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes `dataset` as HDF5 with the frames `frames` gives, for the cameras, image size
// and nuisance names of dataset.metadata.observations. Checks every episode's frames
// (count T + 1, size, finite c) before writing them; through AtomicFile.
void WriteHdf5Dataset(const Dataset& dataset, const std::filesystem::path& path, const FrameSource& frames);

}  // namespace hpn

#endif  // HPN_OBSERVATIONS_H_
