// hpn/dataset_io.h: read and write datasets as HDF5 (.h5, .hdf5) or CSV (.csv).
//
// HDF5 layout (format version 3), in the style of robomimic's files and readable with
// h5py alone:
//
//   /                      attrs: hpn_format = "hpn.dataset", format_version = 3,
//                                 world, seed, dt, command_level, world_config (JSON),
//                                 state_names, state_units, action_names, action_units,
//                                 command_names, command_units, operator_names,
//                                 task_names (string arrays)
//   /data                  attrs: num_episodes, total (transitions)
//   /data/demo_<i>         attrs: episode_id, operator_id, task_id, num_samples,
//                                 success (0 / 1; only where the world records it)
//     states       (T, state_dim)    float64
//     actions      (T, action_dim)   float64
//     next_states  (T, state_dim)    float64
//     commands     (T, command_dim)  float64
//     steps        (T,)              int64
//     phases       (T,)              int32
//     obs/<camera>_rgb       (T + 1, H, W, 3)  uint8, one frame per chunk, gzip
//     obs/<camera>_nuisance  (T + 1, P)        float64, attr names (P strings)
//
//   /data                  attr env_args (JSON), and per demo rewards (0), dones (1 at
//                          the last step), obs/state and next_obs/state (hard links to
//                          states and next_states): what robomimic's tools read
//   /mask/<name>           (n,) demo names of a named subset (DatasetMetadata::masks,
//                          robomimic's filter keys), only where the dataset has masks
//
// (src/robomimic_layout.h says what each holds.) The obs group and the root attributes cameras, image_height, image_width,
// nuisance_names and render_config are there only in a file with rendered frames
// (hpn/observations.h: frame t shows z_t, frame t + 1 the next state). ReadDataset never
// reads the frames, and a Dataset holds none: WriteDataset writes the transitions alone
// (the FrameSource overload in hpn/observations.h writes frames). CSV holds no frames.
//
// CSV layout: two comment lines, then a header and one row per transition:
//
//   # hpn.dataset format_version=3
//   # metadata={...one line of JSON: the fields of DatasetMetadata...}
//   episode,operator,task,step,phase,success,state.<name>...,action.<name>...,
//       next_state.<name>...,command.<name>...
//
// (success: 1, 0, or empty where the world records none, the same on every row of an
// episode.) Version 1 files, without success, still read: an HDF5 file without the
// attribute, a CSV file without the column; version 2 files are version 3 files without
// frames.
//
// Doubles are written in their shortest exact form, so a round trip is bit-exact.
//
// Reading checks everything ValidateDataset checks, plus the file itself, and throws
// DatasetError naming the file, field and episode or row: empty file, truncated or
// corrupted file, wrong format or newer format version, missing field, dimension
// mismatch, NaN/Inf, unknown operator or task id, steps that do not increase within an
// episode, phases outside the task's waypoints; a JSON model file given as a dataset is
// refused as such. Writing goes through AtomicFile:
// a failed write leaves the target as it was.
#ifndef HPN_DATASET_IO_H_
#define HPN_DATASET_IO_H_

#include <filesystem>
#include <optional>
#include <string_view>

#include "hpn/dataset.h"

namespace hpn {

enum class DatasetFormat { kHdf5, kCsv };

// By extension: .h5 / .hdf5 -> kHdf5, .csv -> kCsv. Throws std::invalid_argument
// otherwise.
DatasetFormat DatasetFormatFromPath(const std::filesystem::path& path);

// By content, from a file's first bytes: kHdf5 for the HDF5 signature at offset 0
// ("\x89HDF\r\n\x1a\n", where hpn writes it), kCsv for the first line of an hpn CSV
// dataset; nothing otherwise. The model loaders use it to say "this is a dataset" when
// one is passed where a model file is expected.
std::optional<DatasetFormat> DatasetFormatFromContent(std::string_view head);

Dataset ReadDataset(const std::filesystem::path& path);
// By extension; "-" (standard output) writes CSV.
void WriteDataset(const Dataset& dataset, const std::filesystem::path& path);

Dataset ReadHdf5Dataset(const std::filesystem::path& path);
void WriteHdf5Dataset(const Dataset& dataset, const std::filesystem::path& path);

Dataset ReadCsvDataset(const std::filesystem::path& path);
void WriteCsvDataset(const Dataset& dataset, const std::filesystem::path& path);

}  // namespace hpn

#endif  // HPN_DATASET_IO_H_
