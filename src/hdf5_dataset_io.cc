// HDF5 reader and writer for the layout documented in hpn/dataset_io.h.
#include <H5Cpp.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/episode_stream.h"
#include "episode_streams.h"
#include "hdf5_observations.h"
#include "hdf5_writing.h"
#include "metadata_json.h"
#include "robomimic_layout.h"

namespace hpn {

namespace {

using namespace hdf5;  // NOLINT: the helpers of this file's own format

constexpr const char* kFormatName = "hpn.dataset";

// The file's content; `target` names the file in messages about the frames.
void WriteContent(const Dataset& d, hid_t file, const std::string& target, const FrameSource* frames) {
  const DatasetMetadata& m = d.metadata;
  // A Dataset holds no frames: without a FrameSource the file is written without them.
  static const ObservationMetadata kNoFrames;
  const ObservationMetadata& o = frames != nullptr ? m.observations : kNoFrames;
  const Handle root(H5Gopen2(file, "/", H5P_DEFAULT), "open the root group");
  const hid_t r = root.id();
  WriteStringAttribute(r, "hpn_format", kFormatName);
  WriteScalarAttribute(r, "format_version", H5T_NATIVE_INT, kDatasetFormatVersion);
  WriteStringAttribute(r, "world", m.world);
  WriteScalarAttribute(r, "seed", H5T_NATIVE_UINT64, m.seed);
  WriteScalarAttribute(r, "dt", H5T_NATIVE_DOUBLE, m.dt);
  WriteStringAttribute(r, "command_level", m.command_level);
  WriteStringAttribute(r, "world_config", m.world_config_json);
  WriteStringArrayAttribute(r, "state_names", m.state.names);
  WriteStringArrayAttribute(r, "state_units", m.state.units);
  WriteStringArrayAttribute(r, "action_names", m.action.names);
  WriteStringArrayAttribute(r, "action_units", m.action.units);
  WriteStringArrayAttribute(r, "command_names", m.command.names);
  WriteStringArrayAttribute(r, "command_units", m.command.units);
  WriteStringArrayAttribute(r, "operator_names", m.operator_names);
  WriteStringArrayAttribute(r, "task_names", m.task_names);
  if (!o.empty()) WriteObservationAttributes(r, o);

  const Handle data = CreateGroup(r, "data");
  WriteScalarAttribute(data.id(), "num_episodes", H5T_NATIVE_INT64, static_cast<int64_t>(d.episodes.size()));
  WriteScalarAttribute(data.id(), "total", H5T_NATIVE_INT64, d.num_transitions());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& e = d.episodes[i];
    const Handle demo_group = CreateGroup(data.id(), "demo_" + std::to_string(i));
    const hid_t demo = demo_group.id();
    WriteScalarAttribute(demo, "episode_id", H5T_NATIVE_INT64, e.episode_id);
    WriteScalarAttribute(demo, "operator_id", H5T_NATIVE_INT, e.operator_id);
    WriteScalarAttribute(demo, "task_id", H5T_NATIVE_INT, e.task_id);
    WriteScalarAttribute(demo, "num_samples", H5T_NATIVE_INT64, e.num_transitions());
    if (e.success) WriteScalarAttribute(demo, "success", H5T_NATIVE_INT, *e.success ? 1 : 0);
    WriteMatrix(demo, "states", e.states);
    WriteMatrix(demo, "actions", e.actions);
    WriteMatrix(demo, "next_states", e.next_states);
    WriteMatrix(demo, "commands", e.commands);
    WriteVector(demo, "steps", e.steps, H5T_STD_I64LE, H5T_NATIVE_INT64);
    WriteVector(demo, "phases", e.phases, H5T_STD_I32LE, H5T_NATIVE_INT);
    if (o.empty()) continue;
    const Handle obs = CreateGroup(demo, "obs");
    for (size_t c = 0; c < o.cameras.size(); ++c) {
      const std::string& camera = o.cameras[c];
      const EpisodeFrames f = (*frames)(static_cast<int>(i), static_cast<int>(c));
      CheckFrames(f, o, camera, e.num_transitions(), {target, "", e.episode_id, std::nullopt});
      WriteEpisodeFrames(obs.id(), camera, f, o.nuisance_names);
    }
  }
  WriteRobomimicView(data.id(), d);
  WriteMasks(r, d);
}

// The whole file at `path` (a temporary file): content, then flush and close, so that
// returning means every byte reached the file.
void WriteFile(const Dataset& d, const std::filesystem::path& path, const std::string& target,
               const FrameSource* frames) {
  Hdf5File file(path.string());
  WriteContent(d, file.id(), target, frames);
  file.Close();
}

// ---- reading ---------------------------------------------------------------------
class Reader : public hdf5::FieldReader {
 public:
  using FieldReader::FieldReader;

  Dataset Read() {
    // The core driver reads the whole file in one go: many small datasets then cost
    // memory copies instead of one system call each. Not for a file with rendered
    // frames, which this reader never reads.
    H5::H5File file = Open(H5::FileAccPropList::DEFAULT);
    Note("cameras");
    if (!file.openGroup("/").attrExists("cameras")) {
      file.close();
      H5::FileAccPropList access;
      access.setCore(1 << 20, false);
      file = Open(access);
    }
    H5::Group root = file.openGroup("/");
    Dataset d;
    d.metadata = ReadMetadata(root);
    const DatasetMetadata& m = d.metadata;
    H5::Group data = root.openGroup("data");
    const int64_t num_episodes = NumEpisodes(data);
    d.episodes.reserve(num_episodes);
    std::map<std::string, int64_t> episode_of_demo;
    for (int64_t i = 0; i < num_episodes; ++i) {
      const std::string demo = "demo_" + std::to_string(i);
      d.episodes.push_back(ReadEpisode(data, demo, m));
      episode_of_demo[demo] = d.episodes.back().episode_id;
    }
    d.metadata.masks = ReadMasks(*this, root, episode_of_demo);
    return d;
  }

  H5::H5File Open(const H5::FileAccPropList& access) const {
    H5::H5File file;
    try {
      file.openFile(source_, H5F_ACC_RDONLY, access);
    } catch (const H5::Exception&) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source_},
                         "not a readable HDF5 file (truncated or corrupted?)",
                         "write it again with 'hpn generate' or check the copy");
    }
    return file;
  }

  // The root's attributes (without the masks), after checking the file is an hpn
  // dataset of a version this reader knows; the /data group must exist.
  DatasetMetadata ReadMetadata(H5::Group& root) {
    Note("hpn_format");
    if (!root.attrExists("hpn_format")) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, {source_, "hpn_format"},
                         "an HDF5 file, but not an hpn dataset");
    }
    if (const std::string format = ReadString(root, "hpn_format"); format != kFormatName) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, {source_, "hpn_format"},
                         "format is '" + format + "', expected '" + kFormatName + "'");
    }
    DatasetMetadata m;
    m.format_version = ReadScalar<int>(root, "format_version", H5::PredType::NATIVE_INT);
    if (m.format_version > kDatasetFormatVersion || m.format_version < 1) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, {source_, "format_version"},
                         "format version " + std::to_string(m.format_version) +
                             " is not supported (this hpn reads 1.." +
                             std::to_string(kDatasetFormatVersion) + ")",
                         "upgrade hpn to read newer files");
    }
    m.world = ReadString(root, "world");
    m.seed = ReadScalar<uint64_t>(root, "seed", H5::PredType::NATIVE_UINT64);
    m.dt = ReadScalar<double>(root, "dt", H5::PredType::NATIVE_DOUBLE);
    m.command_level = ReadString(root, "command_level");
    m.world_config_json = ReadString(root, "world_config");
    m.state.names = ReadStringArray(root, "state_names");
    m.state.units = ReadStringArray(root, "state_units");
    m.action.names = ReadStringArray(root, "action_names");
    m.action.units = ReadStringArray(root, "action_units");
    m.command.names = ReadStringArray(root, "command_names");
    m.command.units = ReadStringArray(root, "command_units");
    m.operator_names = ReadStringArray(root, "operator_names");
    m.task_names = ReadStringArray(root, "task_names");
    m.observations = ReadObservationAttributes(*this, root);
    Note("data");
    if (!root.nameExists("data")) {
      throw DatasetError(DatasetErrorKind::kMissingField, {source_, "data"},
                         "the file has no /data group");
    }
    return m;
  }

  // /data's num_episodes, checked against the groups it holds.
  int64_t NumEpisodes(H5::Group& data) {
    const int64_t num_episodes =
        ReadScalar<int64_t>(data, "num_episodes", H5::PredType::NATIVE_INT64);
    if (num_episodes <= 0) {
      throw DatasetError(DatasetErrorKind::kEmptyFile, {source_, "data"},
                         "the file holds no episodes");
    }
    // Before reserving: a corrupted count must not size an allocation.
    const auto num_groups = static_cast<int64_t>(data.getNumObjs());
    if (num_episodes > num_groups) {
      throw DatasetError(DatasetErrorKind::kMissingField, {source_, "num_episodes"},
                         "num_episodes is " + std::to_string(num_episodes) + ", but /data holds " +
                             std::to_string(num_groups) + " groups");
    }
    return num_episodes;
  }

  Episode ReadEpisode(H5::Group& data, const std::string& name, const DatasetMetadata& m) {
    Note("data/" + name);
    if (!data.nameExists(name)) {
      throw DatasetError(DatasetErrorKind::kMissingField, {source_, "data/" + name},
                         "the group is missing (num_episodes says it exists)");
    }
    H5::Group demo = data.openGroup(name);
    Episode e;
    e.episode_id = ReadScalar<int64_t>(demo, "episode_id", H5::PredType::NATIVE_INT64);
    episode_ = e.episode_id;
    e.operator_id = ReadScalar<int>(demo, "operator_id", H5::PredType::NATIVE_INT);
    e.task_id = ReadScalar<int>(demo, "task_id", H5::PredType::NATIVE_INT);
    const int64_t t = ReadScalar<int64_t>(demo, "num_samples", H5::PredType::NATIVE_INT64);
    e.states = ReadMatrix(demo, "states", t, m.state.size());
    e.actions = ReadMatrix(demo, "actions", t, m.action.size());
    e.next_states = ReadMatrix(demo, "next_states", t, m.state.size());
    e.commands = ReadMatrix(demo, "commands", t, m.command.size());
    e.steps = ReadVector<int64_t>(demo, "steps", t, H5::PredType::NATIVE_INT64);
    e.phases = ReadVector<int>(demo, "phases", t, H5::PredType::NATIVE_INT);
    if (demo.attrExists("success")) {
      const int success = ReadScalar<int>(demo, "success", H5::PredType::NATIVE_INT);
      if (success != 0 && success != 1) {
        throw DatasetError(DatasetErrorKind::kCorrupted, At("success"),
                           "is " + std::to_string(success) + ", but must be 0 or 1");
      }
      e.success = success == 1;
    }
    episode_.reset();
    return e;
  }

};

}  // namespace

namespace {

void WriteHdf5(const Dataset& dataset, const std::filesystem::path& path, const FrameSource* frames) {
  const Hdf5Lock lock;  // no read's check may fork while libhdf5 is busy here
  SilenceHdf5();
  ValidateDataset(dataset, path.string());
  CheckUniqueEpisodeIds(dataset, path.string(), "which the file could not tell apart when read back");
  WriteFileAtomically(path, [&](const std::filesystem::path& temp) {
    try {
      WriteFile(dataset, temp, path.string(), frames);
    } catch (const Hdf5WriteError& e) {
      throw DatasetError(DatasetErrorKind::kIo, {path.string()}, std::string("cannot write the HDF5 file: ") + e.what(),
                         "check the folder is writable and the disk has room; the old file is unchanged");
    }
  });
}

}  // namespace

void WriteHdf5Dataset(const Dataset& dataset, const std::filesystem::path& path) {
  WriteHdf5(dataset, path, nullptr);
}

void WriteHdf5Dataset(const Dataset& dataset, const std::filesystem::path& path, const FrameSource& frames) {
  WriteHdf5(dataset, path, &frames);
}

namespace {

// The file's size, after checking there is a file to read.
int64_t ReadableSize(const std::filesystem::path& path) {
  SilenceHdf5();
  const std::string source = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw DatasetError(DatasetErrorKind::kIo, {source}, "no such file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (size == 0) {
    throw DatasetError(DatasetErrorKind::kEmptyFile, {source}, "the file is empty");
  }
  internal::RefuseModelFile(path);
  return static_cast<int64_t>(size);
}

// HDF5's exceptions as the file's DatasetError.
template <typename F>
auto Hdf5Reading(const std::string& source, F&& read) {
  try {
    return read();
  } catch (const H5::Exception& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source}, "HDF5 read failed: " + e.getDetailMsg());
  }
}

// File access with HDF5's default driver and a metadata cache of at most 4 MiB. A
// stream visits every demo group once: the default cache (up to 32 MiB) would keep
// their object headers for nothing.
H5::FileAccPropList SmallMetadataCache() {
  H5::FileAccPropList access;
  H5AC_cache_config_t config;
  config.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  H5Pget_mdc_config(access.getId(), &config);
  config.set_initial_size = true;
  config.initial_size = 1 << 20;
  config.min_size = 1 << 20;
  config.max_size = 4 << 20;
  H5Pset_mdc_config(access.getId(), &config);
  return access;
}

// One demo group per Next(), with HDF5's default driver: the file is never read whole.
//
// The check (hdf5_read_guard.h) runs once, at open: the child opens the file and reads
// every episode in order, as Next() will, one at a time. A fork per episode would cost
// more than the read (each fork copies the page tables and makes the caller's next
// writes fault): 11 ms an episode here. The caller's reads then repeat the child's calls
// in the same order, though not from a byte-identical heap (its own work runs between
// them). A DatasetError of one episode is the caller's to meet in Next(): the child
// skips it and checks the next episode.
class Hdf5EpisodeStream final : public EpisodeStream {
 public:
  Hdf5EpisodeStream(const std::string& source, int64_t file_size)
      : EpisodeStream(source), reader_(source, file_size), file_size_(file_size) {
    const Hdf5Lock lock;
    CheckInChild({source}, file_size, [&] {
      Hdf5Reading(source, [&] { return Open(); });
      while (next_ < num_episodes_) {
        try {
          ReadNext();
        } catch (const DatasetError&) {
        }
      }
    });
    Hdf5Reading(source, [&] { return Open(); });
    ValidateMetadata(metadata_, source);
  }
  // Closing is a libhdf5 call too: under the lock, like every other (hdf5_read_guard.h).
  ~Hdf5EpisodeStream() override {
    const Hdf5Lock lock;
    try {
      data_.close();
      file_.close();
    } catch (const H5::Exception&) {  // a file that failed to open: nothing to close
    }
  }
  const DatasetMetadata& metadata() const override { return metadata_; }
  std::optional<int64_t> num_transitions() const override { return total_; }

 private:
  // The file, its metadata and episode count: the reads at open.
  int Open() {
    file_ = reader_.Open(SmallMetadataCache());
    H5::Group root = file_.openGroup("/");
    metadata_ = reader_.ReadMetadata(root);
    data_ = root.openGroup("data");
    num_episodes_ = reader_.NumEpisodes(data_);
    // The writer's count of transitions, trusted only as far as the file could hold
    // them: it sizes a reservation (a wrong one costs a regrowth, never a wrong table).
    reader_.Note("total");
    if (data_.attrExists("total")) {
      const int64_t total = reader_.ReadScalar<int64_t>(data_, "total", H5::PredType::NATIVE_INT64);
      const int64_t per_transition =
          int64_t{2 * metadata_.state.size() + metadata_.action.size() + metadata_.command.size()} *
              static_cast<int64_t>(sizeof(double)) +
          28;  // the ids and steps of TransitionTable
      if (total > 0 && total <= kMaxExpansion * file_size_ / per_transition) total_ = total;
    }
    return 0;
  }

  std::optional<Episode> ReadNext() override {
    if (next_ == num_episodes_) return std::nullopt;
    const std::string demo = "demo_" + std::to_string(next_++);
    const Hdf5Lock lock;
    return Hdf5Reading(source(), [&] { return reader_.ReadEpisode(data_, demo, metadata_); });
  }

  Reader reader_;
  int64_t file_size_;
  H5::H5File file_;
  H5::Group data_;
  DatasetMetadata metadata_;
  int64_t num_episodes_ = 0, next_ = 0;
  std::optional<int64_t> total_;
};

}  // namespace

Dataset ReadHdf5Dataset(const std::filesystem::path& path) {
  const int64_t size = ReadableSize(path);
  const std::string source = path.string();
  Dataset dataset =
      GuardedRead({source}, size, [&] { return Hdf5Reading(source, [&] { return Reader(source, size).Read(); }); });
  ValidateDataset(dataset, source);
  return dataset;
}

namespace internal {

std::unique_ptr<EpisodeStream> OpenHdf5EpisodeStream(const std::filesystem::path& path) {
  const int64_t size = ReadableSize(path);
  return std::make_unique<Hdf5EpisodeStream>(path.string(), size);
}

}  // namespace internal

}  // namespace hpn
