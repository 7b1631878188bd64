// HDF5 reader and writer for the layout documented in hpn/dataset_io.h.
#include <H5Cpp.h>

#include <filesystem>
#include <string>
#include <vector>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "metadata_json.h"

namespace hpn {

namespace {

constexpr const char* kFormatName = "hpn.dataset";

// HDF5 prints every error stack to stderr by default; hpn turns them into exceptions.
void SilenceHdf5() {
  static const bool silenced = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)silenced;
}

// ---- writing ---------------------------------------------------------------------

// Creation properties without modification times, so the same data gives the same bytes.
H5::DSetCreatPropList UntimedDatasetProperties() {
  H5::DSetCreatPropList properties;
  H5Pset_obj_track_times(properties.getId(), false);
  return properties;
}

H5::Group CreateUntimedGroup(H5::Group& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  const hid_t id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("CreateUntimedGroup", "cannot create " + name);
  H5::Group group(id);
  H5Gclose(id);  // H5::Group took its own reference
  return group;
}

void WriteStringAttribute(H5::H5Object& object, const char* name, const std::string& value) {
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

void WriteStringArrayAttribute(H5::H5Object& object, const char* name,
                               const std::vector<std::string>& values) {
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t size = values.size();
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(1, &size));
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  attribute.write(type, pointers.data());
}

template <typename T>
void WriteScalarAttribute(H5::H5Object& object, const char* name, const H5::PredType& type,
                          T value) {
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, &value);
}

// A dim x T column-major matrix is a (T, dim) row-major array: written as is.
void WriteMatrix(H5::Group& group, const char* name, const Eigen::MatrixXd& values) {
  const hsize_t dims[2] = {static_cast<hsize_t>(values.cols()),
                           static_cast<hsize_t>(values.rows())};
  H5::DataSet dataset = group.createDataSet(name, H5::PredType::IEEE_F64LE,
                                            H5::DataSpace(2, dims),
                                            UntimedDatasetProperties());
  dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
}

template <typename T>
void WriteVector(H5::Group& group, const char* name, const std::vector<T>& values,
                 const H5::PredType& file_type, const H5::PredType& memory_type) {
  const hsize_t size = values.size();
  H5::DataSet dataset = group.createDataSet(name, file_type, H5::DataSpace(1, &size),
                                            UntimedDatasetProperties());
  dataset.write(values.data(), memory_type);
}

void WriteFile(const Dataset& d, const std::filesystem::path& path) {
  const DatasetMetadata& m = d.metadata;
  H5::H5File file(path.string(), H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  WriteStringAttribute(root, "hpn_format", kFormatName);
  WriteScalarAttribute(root, "format_version", H5::PredType::NATIVE_INT, kDatasetFormatVersion);
  WriteStringAttribute(root, "world", m.world);
  WriteScalarAttribute(root, "seed", H5::PredType::NATIVE_UINT64, m.seed);
  WriteScalarAttribute(root, "dt", H5::PredType::NATIVE_DOUBLE, m.dt);
  WriteStringAttribute(root, "command_level", m.command_level);
  WriteStringAttribute(root, "world_config", m.world_config_json);
  WriteStringArrayAttribute(root, "state_names", m.state.names);
  WriteStringArrayAttribute(root, "state_units", m.state.units);
  WriteStringArrayAttribute(root, "action_names", m.action.names);
  WriteStringArrayAttribute(root, "action_units", m.action.units);
  WriteStringArrayAttribute(root, "command_names", m.command.names);
  WriteStringArrayAttribute(root, "command_units", m.command.units);
  WriteStringArrayAttribute(root, "operator_names", m.operator_names);
  WriteStringArrayAttribute(root, "task_names", m.task_names);

  H5::Group data = CreateUntimedGroup(root, "data");
  WriteScalarAttribute(data, "num_episodes", H5::PredType::NATIVE_INT64,
                       static_cast<int64_t>(d.episodes.size()));
  WriteScalarAttribute(data, "total", H5::PredType::NATIVE_INT64, d.num_transitions());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& e = d.episodes[i];
    H5::Group demo = CreateUntimedGroup(data, "demo_" + std::to_string(i));
    WriteScalarAttribute(demo, "episode_id", H5::PredType::NATIVE_INT64, e.episode_id);
    WriteScalarAttribute(demo, "operator_id", H5::PredType::NATIVE_INT, e.operator_id);
    WriteScalarAttribute(demo, "task_id", H5::PredType::NATIVE_INT, e.task_id);
    WriteScalarAttribute(demo, "num_samples", H5::PredType::NATIVE_INT64,
                         e.num_transitions());
    if (e.success) WriteScalarAttribute(demo, "success", H5::PredType::NATIVE_INT, *e.success ? 1 : 0);
    WriteMatrix(demo, "states", e.states);
    WriteMatrix(demo, "actions", e.actions);
    WriteMatrix(demo, "next_states", e.next_states);
    WriteMatrix(demo, "commands", e.commands);
    WriteVector(demo, "steps", e.steps, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64);
    WriteVector(demo, "phases", e.phases, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT);
  }
}

// ---- reading ---------------------------------------------------------------------

// Deflate, the strongest filter HDF5 ships, compresses by at most ~1032:1, so a dataset
// cannot hold more than this many bytes per byte of file: a corrupted shape that asks
// for more is refused before anything is allocated for it.
constexpr int64_t kMaxExpansion = 1100;

class Reader {
 public:
  Reader(std::string source, int64_t file_size)
      : source_(std::move(source)),
        file_size_(file_size),
        budget_(kMaxExpansion * file_size + (int64_t{1} << 20)) {}

  Dataset Read() {
    // The core driver reads the whole file in one go: many small datasets then cost
    // memory copies instead of one system call each.
    H5::FileAccPropList access;
    access.setCore(1 << 20, false);
    H5::H5File file;
    try {
      file.openFile(source_, H5F_ACC_RDONLY, access);
    } catch (const H5::Exception&) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source_},
                         "not a readable HDF5 file (truncated or corrupted?)",
                         "write it again with 'hpn generate' or check the copy");
    }
    H5::Group root = file.openGroup("/");
    if (!root.attrExists("hpn_format")) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, {source_, "hpn_format"},
                         "an HDF5 file, but not an hpn dataset");
    }
    if (const std::string format = ReadString(root, "hpn_format"); format != kFormatName) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, {source_, "hpn_format"},
                         "format is '" + format + "', expected '" + kFormatName + "'");
    }
    Dataset d;
    DatasetMetadata& m = d.metadata;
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

    if (!root.nameExists("data")) {
      throw DatasetError(DatasetErrorKind::kMissingField, {source_, "data"},
                         "the file has no /data group");
    }
    H5::Group data = root.openGroup("data");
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
    d.episodes.reserve(num_episodes);
    for (int64_t i = 0; i < num_episodes; ++i) {
      d.episodes.push_back(ReadEpisode(data, "demo_" + std::to_string(i), m));
    }
    return d;
  }

 private:
  Episode ReadEpisode(H5::Group& data, const std::string& name, const DatasetMetadata& m) {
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

  FileLocation At(const std::string& field) const {
    return {source_, field, episode_, std::nullopt};
  }

  void RequireAttribute(H5::H5Object& object, const char* name) const {
    if (!object.attrExists(name)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At(name), "attribute is missing");
    }
  }

  // Charges `count` values of `element_size` bytes against what the file can hold,
  // before they are allocated.
  void Charge(const char* field, int64_t count, int64_t element_size) {
    if (count < 0 || (element_size > 0 && count > budget_ / element_size)) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field),
                         "declares " + std::to_string(count) + " values, more than a file of " +
                             std::to_string(file_size_) + " bytes can hold, even compressed");
    }
    budget_ -= count * element_size;
  }

  // Attributes hpn writes hold one value; reading an array into one would overrun it.
  void RequireSingleValue(const H5::Attribute& attribute, const char* name) const {
    if (attribute.getSpace().getSimpleExtentNpoints() != 1) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                         "expected a single value, found " +
                             std::to_string(attribute.getSpace().getSimpleExtentNpoints()));
    }
  }

  H5::DataSet OpenDataset(H5::Group& group, const char* name) const {
    if (!group.nameExists(name)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At(name), "dataset is missing");
    }
    return group.openDataSet(name);
  }

  // Runs an HDF5 read, turning a library failure into a DatasetError about `field`.
  template <typename Fn>
  auto Guarded(const char* field, Fn&& read) const {
    try {
      return read();
    } catch (const H5::Exception& e) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field),
                         "cannot be read: " + e.getDetailMsg());
    }
  }

  // Read through the C API: the C++ API's string read copies a null pointer (an empty
  // variable-length string in a damaged file) into std::string.
  std::string ReadString(H5::H5Object& object, const char* name) {
    RequireAttribute(object, name);
    return Guarded(name, [&] {
      H5::Attribute attribute = object.openAttribute(name);
      RequireSingleValue(attribute, name);
      if (attribute.getTypeClass() != H5T_STRING) {
        throw DatasetError(DatasetErrorKind::kCorrupted, At(name), "expected a string");
      }
      const H5::StrType file_type = attribute.getStrType();
      if (file_type.isVariableStr()) {
        const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
        char* text = nullptr;
        attribute.read(type, &text);
        std::string value = text ? text : "";
        H5free_memory(text);
        return value;
      }
      Charge(name, static_cast<int64_t>(file_type.getSize()), 1);
      std::string value(file_type.getSize(), '\0');
      attribute.read(H5::StrType(H5::PredType::C_S1, value.size()), value.data());
      value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
      return value;
    });
  }

  std::vector<std::string> ReadStringArray(H5::H5Object& object, const char* name) {
    RequireAttribute(object, name);
    return Guarded(name, [&] {
      H5::Attribute attribute = object.openAttribute(name);
      H5::DataSpace space = attribute.getSpace();
      if (space.getSimpleExtentNdims() != 1) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "expected a 1-D array of strings");
      }
      hsize_t size = 0;
      space.getSimpleExtentDims(&size);
      Charge(name, static_cast<int64_t>(size), static_cast<int64_t>(sizeof(char*)));
      const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
      std::vector<char*> pointers(size, nullptr);
      attribute.read(type, pointers.data());
      std::vector<std::string> values;
      for (const char* p : pointers) values.emplace_back(p ? p : "");
      H5Dvlen_reclaim(type.getId(), space.getId(), H5P_DEFAULT, pointers.data());
      return values;
    });
  }

  template <typename T>
  T ReadScalar(H5::H5Object& object, const char* name, const H5::PredType& type) const {
    RequireAttribute(object, name);
    return Guarded(name, [&] {
      T value{};
      H5::Attribute attribute = object.openAttribute(name);
      RequireSingleValue(attribute, name);
      attribute.read(type, &value);
      return value;
    });
  }

  // Reads a (T, dim) array into a dim x T matrix, checking the shape first.
  Eigen::MatrixXd ReadMatrix(H5::Group& group, const char* name, int64_t t, int dim) {
    H5::DataSet dataset = OpenDataset(group, name);
    return Guarded(name, [&] {
      H5::DataSpace space = dataset.getSpace();
      hsize_t dims[2] = {0, 0};
      if (space.getSimpleExtentNdims() != 2) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "expected a 2-D array (T, dim)");
      }
      space.getSimpleExtentDims(dims);
      if (static_cast<int64_t>(dims[0]) != t || static_cast<int64_t>(dims[1]) != dim) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "shape is (" + std::to_string(dims[0]) + ", " +
                               std::to_string(dims[1]) + "), expected (" +
                               std::to_string(t) + ", " + std::to_string(dim) + ")",
                           "num_samples and the metadata's names fix the shape");
      }
      Charge(name, t, int64_t{dim} * static_cast<int64_t>(sizeof(double)));
      Eigen::MatrixXd values(dim, t);
      dataset.read(values.data(), H5::PredType::NATIVE_DOUBLE);
      return values;
    });
  }

  template <typename T>
  std::vector<T> ReadVector(H5::Group& group, const char* name, int64_t t,
                            const H5::PredType& type) {
    H5::DataSet dataset = OpenDataset(group, name);
    return Guarded(name, [&] {
      H5::DataSpace space = dataset.getSpace();
      hsize_t size = 0;
      if (space.getSimpleExtentNdims() != 1) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "expected a 1-D array (T,)");
      }
      space.getSimpleExtentDims(&size);
      if (static_cast<int64_t>(size) != t) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "length is " + std::to_string(size) + ", expected " +
                               std::to_string(t));
      }
      Charge(name, t, static_cast<int64_t>(sizeof(T)));
      std::vector<T> values(t);
      dataset.read(values.data(), type);
      return values;
    });
  }

  std::string source_;
  std::optional<int64_t> episode_;
  int64_t file_size_;
  int64_t budget_;  // bytes the rest of the file can still hold
};

}  // namespace

void WriteHdf5Dataset(const Dataset& dataset, const std::filesystem::path& path) {
  SilenceHdf5();
  ValidateDataset(dataset, path.string());
  WriteFileAtomically(path, [&](const std::filesystem::path& temp) {
    try {
      WriteFile(dataset, temp);
    } catch (const H5::Exception& e) {
      throw DatasetError(DatasetErrorKind::kIo, {path.string()},
                         "HDF5 write failed: " + e.getDetailMsg(),
                         "check the folder exists and is writable");
    }
  });
}

Dataset ReadHdf5Dataset(const std::filesystem::path& path) {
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
  Dataset dataset;
  try {
    dataset = Reader(source, static_cast<int64_t>(size)).Read();
  } catch (const H5::Exception& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source},
                       "HDF5 read failed: " + e.getDetailMsg());
  }
  ValidateDataset(dataset, source);
  return dataset;
}

}  // namespace hpn
