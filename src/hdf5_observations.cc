// Rendered observations in hpn's HDF5 dataset files: the layout of hpn/observations.h.
#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hdf5_observations.h"
#include "hpn/dataset_io.h"
#include "hpn/internal/check.h"
#include "hpn/internal/comma_list.h"

namespace hpn {

namespace hdf5 {

namespace {

std::string RgbName(const std::string& camera) { return camera + "_rgb"; }
std::string NuisanceName(const std::string& camera) { return camera + "_nuisance"; }

}  // namespace

void CheckFrames(const EpisodeFrames& f, const ObservationMetadata& o, const std::string& camera, int64_t transitions,
                 const FileLocation& where) {
  const auto fail = [&](const std::string& field, const std::string& what) {
    FileLocation at = where;
    at.field = field;
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, at, what);
  };
  if (f.num_frames() != transitions + 1) {
    fail(NuisanceName(camera), "holds " + std::to_string(f.num_frames()) + " frames, but an episode of " +
                                   std::to_string(transitions) + " transitions has " +
                                   std::to_string(transitions + 1));
  }
  if (f.height != o.image_height || f.width != o.image_width ||
      f.rgb.size() != static_cast<size_t>(f.num_frames()) * f.frame_bytes()) {
    fail(RgbName(camera), "frames are " + std::to_string(f.height) + " x " + std::to_string(f.width) + " (" +
                              std::to_string(f.rgb.size()) + " bytes), expected " +
                              std::to_string(o.image_height) + " x " + std::to_string(o.image_width) + " x 3 each");
  }
  if (f.nuisance.rows() != static_cast<int64_t>(o.nuisance_names.size())) {
    fail(NuisanceName(camera), "has " + std::to_string(f.nuisance.rows()) + " values per frame, but " +
                                   std::to_string(o.nuisance_names.size()) + " names");
  }
  for (int64_t t = 0; t < f.nuisance.cols(); ++t) {
    for (int64_t k = 0; k < f.nuisance.rows(); ++k) {
      if (!std::isfinite(f.nuisance(k, t))) {
        FileLocation at = where;
        at.field = NuisanceName(camera) + "." + o.nuisance_names[k];
        at.row = t;
        throw DatasetError(DatasetErrorKind::kNonFinite, at, "is " + internal::FormatValue(f.nuisance(k, t)));
      }
    }
  }
}

void WriteObservationAttributes(hid_t root, const ObservationMetadata& o) {
  WriteStringArrayAttribute(root, "cameras", o.cameras);
  WriteScalarAttribute(root, "image_height", H5T_NATIVE_INT, o.image_height);
  WriteScalarAttribute(root, "image_width", H5T_NATIVE_INT, o.image_width);
  WriteStringArrayAttribute(root, "nuisance_names", o.nuisance_names);
  WriteStringAttribute(root, "render_config", o.render_config_json);
}

void WriteEpisodeFrames(hid_t obs, const std::string& camera, const EpisodeFrames& f,
                        const std::vector<std::string>& nuisance_names) {
  // One frame per chunk, deflated: reading frame t reads one chunk.
  const hsize_t dims[4] = {static_cast<hsize_t>(f.num_frames()), static_cast<hsize_t>(f.height),
                           static_cast<hsize_t>(f.width), 3};
  const hsize_t chunk[4] = {1, dims[1], dims[2], 3};
  const Handle properties = UntimedDatasetProperties();
  Check(H5Pset_chunk(properties.id(), 4, chunk), "set the frames' chunks");
  Check(H5Pset_deflate(properties.id(), 4), "set the frames' compression");
  const Handle space(H5Screate_simple(4, dims, nullptr), "create a dataspace");
  const std::string rgb_name = RgbName(camera);
  const Handle rgb = CreateDataset(obs, rgb_name, H5T_STD_U8LE, space.id(), properties.id());
  Check(H5Dwrite(rgb.id(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.rgb.data()), "write dataset " + rgb_name);
  const std::string nuisance_name = NuisanceName(camera);
  WriteMatrix(obs, nuisance_name.c_str(), f.nuisance);  // (T + 1, P)
  const Handle nuisance(H5Dopen2(obs, nuisance_name.c_str(), H5P_DEFAULT), "open dataset " + nuisance_name);
  WriteStringArrayAttribute(nuisance.id(), "names", nuisance_names);
}

ObservationMetadata ReadObservationAttributes(FieldReader& reader, H5::Group& root) {
  ObservationMetadata o;
  if (!root.attrExists("cameras")) return o;
  o.cameras = reader.ReadStringArray(root, "cameras");
  o.image_height = reader.ReadScalar<int>(root, "image_height", H5::PredType::NATIVE_INT);
  o.image_width = reader.ReadScalar<int>(root, "image_width", H5::PredType::NATIVE_INT);
  o.nuisance_names = reader.ReadStringArray(root, "nuisance_names");
  o.render_config_json = reader.ReadString(root, "render_config");
  return o;
}

EpisodeFrames ReadEpisodeFrames(FieldReader& reader, H5::Group& demo, const ObservationMetadata& o,
                                const std::string& camera, int64_t transitions) {
  const FileLocation where = reader.At("obs");
  if (!demo.nameExists("obs")) {
    throw DatasetError(DatasetErrorKind::kMissingField, where, "group is missing (the file names cameras)");
  }
  H5::Group obs = demo.openGroup("obs");
  const std::string rgb_name = RgbName(camera), nuisance_name = NuisanceName(camera);
  EpisodeFrames f;
  f.height = o.image_height;
  f.width = o.image_width;
  f.nuisance = reader.ReadMatrix(obs, nuisance_name.c_str(), transitions + 1,
                                 static_cast<int>(o.nuisance_names.size()));
  H5::DataSet nuisance = obs.openDataSet(nuisance_name);
  if (reader.ReadStringArray(nuisance, "names") != o.nuisance_names) {
    throw DatasetError(DatasetErrorKind::kCorrupted, reader.At(nuisance_name),
                       "its names attribute differs from the file's nuisance_names");
  }
  H5::DataSet rgb = reader.OpenDataset(obs, rgb_name.c_str());
  reader.Guarded(rgb_name.c_str(), [&] {
    const H5::DataType type = rgb.getDataType();
    if (type.getClass() != H5T_INTEGER || type.getSize() != 1 || rgb.getIntType().getSign() != H5T_SGN_NONE) {
      throw DatasetError(DatasetErrorKind::kCorrupted, reader.At(rgb_name),
                         "has the wrong element type: frames are uint8 (0..255 per channel)");
    }
    H5::DataSpace space = rgb.getSpace();
    hsize_t dims[4] = {0, 0, 0, 0};
    if (space.getSimpleExtentNdims() != 4) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, reader.At(rgb_name),
                         "expected a 4-D array (T + 1, H, W, 3)");
    }
    space.getSimpleExtentDims(dims);
    if (static_cast<int64_t>(dims[0]) != transitions + 1 || static_cast<int>(dims[1]) != o.image_height ||
        static_cast<int>(dims[2]) != o.image_width || dims[3] != 3) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, reader.At(rgb_name),
                         "shape is (" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) + ", " +
                             std::to_string(dims[2]) + ", " + std::to_string(dims[3]) + "), expected (" +
                             std::to_string(transitions + 1) + ", " + std::to_string(o.image_height) + ", " +
                             std::to_string(o.image_width) + ", 3)",
                         "num_samples and the file's image_height / image_width fix the shape");
    }
    reader.Charge(rgb_name.c_str(), transitions + 1, static_cast<int64_t>(f.frame_bytes()));
    f.rgb.resize(static_cast<size_t>(transitions + 1) * f.frame_bytes());
    rgb.read(f.rgb.data(), H5::PredType::NATIVE_UINT8);
    return 0;
  });
  CheckFrames(f, o, camera, transitions, where);
  return f;
}

}  // namespace hdf5

namespace {

int64_t FileSize(const std::filesystem::path& path) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "cannot read the file's size: " + error.message());
  return static_cast<int64_t>(size);
}

}  // namespace

struct ObservationReader::Impl {
  std::filesystem::path path;
  DatasetMetadata metadata;
  std::vector<int64_t> transitions;
  std::vector<int64_t> episode_ids;  // what messages name
  H5::H5File file;
};

ObservationReader::ObservationReader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()) {
  // The transitions and metadata come through the dataset reader (every check it makes);
  // the frames stay on disk until asked for.
  const Dataset dataset = ReadHdf5Dataset(path);
  impl_->path = path;
  impl_->metadata = dataset.metadata;
  if (impl_->metadata.observations.empty()) {
    throw DatasetError(DatasetErrorKind::kMissingField, {path.string(), "cameras"},
                       "the file holds no rendered observations",
                       "render the dataset's frames first (hpn generate renders them, models::WriteRenderedDataset too)");
  }
  for (const Episode& e : dataset.episodes) {
    impl_->transitions.push_back(e.num_transitions());
    impl_->episode_ids.push_back(e.episode_id);
  }
  hdf5::SilenceHdf5();
  const auto open = [&] {
    try {
      impl_->file.openFile(path.string(), H5F_ACC_RDONLY);
    } catch (const H5::Exception& e) {
      throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "cannot open: " + e.getDetailMsg());
    }
  };
  // The check (hdf5_read_guard.h) runs once, here: the child opens the file and reads
  // every episode's frames from every camera, as Read() would; a fork per Read() would
  // cost more than most reads. A DatasetError of one Read() is its caller's to meet.
  const hdf5::Hdf5Lock lock;
  hdf5::CheckInChild({path.string()}, FileSize(path), [&] {
    open();
    for (int e = 0; e < num_episodes(); ++e) {
      for (const std::string& camera : impl_->metadata.observations.cameras) {
        try {
          Read(e, camera);
        } catch (const DatasetError&) {
        }
      }
    }
  });
  open();
}

ObservationReader::~ObservationReader() {
  const hdf5::Hdf5Lock lock;  // closing the file is a libhdf5 call (hdf5_read_guard.h)
  impl_.reset();
}

const DatasetMetadata& ObservationReader::metadata() const { return impl_->metadata; }
int ObservationReader::num_episodes() const { return static_cast<int>(impl_->transitions.size()); }

int64_t ObservationReader::num_transitions(int episode_index) const {
  if (episode_index < 0 || episode_index >= num_episodes()) {
    internal::ThrowInvalidArgument("ObservationReader", "episode_index",
                                   "is " + std::to_string(episode_index) + ", but the file holds " +
                                       std::to_string(num_episodes()) + " episodes.");
  }
  return impl_->transitions[episode_index];
}

EpisodeFrames ObservationReader::Read(int episode_index, std::string_view camera) const {
  const int64_t transitions = num_transitions(episode_index);
  const ObservationMetadata& o = impl_->metadata.observations;
  if (std::find(o.cameras.begin(), o.cameras.end(), camera) == o.cameras.end()) {
    internal::ThrowInvalidArgument("ObservationReader::Read", "camera",
                                   "'" + std::string(camera) + "' is not in the file (it has " +
                                       internal::CommaList(o.cameras) + ").");
  }
  const std::string source = impl_->path.string();
  const int64_t size = FileSize(impl_->path);
  const std::string demo_name = "data/demo_" + std::to_string(episode_index);
  const FileLocation where{source, demo_name, impl_->episode_ids[episode_index], std::nullopt};
  const hdf5::Hdf5Lock lock;  // checked at open (the constructor)
  hdf5::FieldReader reader(source, size);
  try {
    hdf5::NoteReading(where);
    H5::Group demo = impl_->file.openGroup(demo_name);
    reader.set_episode(impl_->episode_ids[episode_index]);
    return hdf5::ReadEpisodeFrames(reader, demo, o, std::string(camera), transitions);
  } catch (const H5::Exception& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, where, "HDF5 read failed: " + e.getDetailMsg());
  }
}

}  // namespace hpn
