#include "hpn/robomimic_import.h"

#include <H5Cpp.h>

#include <algorithm>
#include <set>

#include "hdf5_support.h"
#include "hpn/error.h"
#include "robomimic_layout.h"

namespace hpn {

namespace {

using hdf5::FieldReader;

// The N of "demo_N", or nothing for another name.
std::optional<int64_t> DemoNumber(const std::string& name) {
  if (name.rfind("demo_", 0) != 0 || name.size() == 5 || name.size() > 23) return std::nullopt;
  for (size_t i = 5; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return std::nullopt;
  }
  return std::stoll(name.substr(5));
}

// The last path component: "obs/robot0_joint_pos" -> "robot0_joint_pos".
std::string BaseName(const std::string& key) { return key.substr(key.find_last_of('/') + 1); }

class Importer : public FieldReader {
 public:
  Importer(std::string source, int64_t size, const RobomimicImport& options)
      : FieldReader(std::move(source), size), options_(options) {}

  Dataset Import() {
    H5::H5File file;
    try {
      file.openFile(source_, H5F_ACC_RDONLY);
    } catch (const H5::Exception&) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source_}, "not a readable HDF5 file (truncated or corrupted?)");
    }
    H5::Group root = file.openGroup("/");
    if (root.attrExists("hpn_format")) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, {source_}, "this is an hpn dataset already",
                         "read it as it is, as any hpn dataset");
    }
    if (!root.nameExists("data")) {
      throw DatasetError(DatasetErrorKind::kMissingField, {source_, "data"},
                         "no /data group: not a robomimic dataset (its demos live in /data/demo_<N>)");
    }
    H5::Group data = root.openGroup("data");
    const nlohmann::json env_args = EnvArgs(data);
    std::vector<std::pair<int64_t, std::string>> demos;
    for (hsize_t i = 0; i < data.getNumObjs(); ++i) {
      const std::string name = data.getObjnameByIdx(i);
      if (data.getObjTypeByIdx(i) != H5G_GROUP) continue;
      const std::optional<int64_t> n = DemoNumber(name);
      if (!n) {
        throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "data/" + name},
                           "a group of /data that is not named demo_<N>");
      }
      demos.emplace_back(*n, name);
    }
    if (demos.empty()) throw DatasetError(DatasetErrorKind::kEmptyFile, {source_, "data"}, "the file holds no demos");
    std::sort(demos.begin(), demos.end());
    for (size_t i = 1; i < demos.size(); ++i) {
      if (demos[i].first == demos[i - 1].first) {
        throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "data/" + demos[i].second},
                           "numbers the same episode as data/" + demos[i - 1].second);
      }
    }
    // next_obs/ where every demo has every state key's successor, else the following step.
    use_next_obs_ = true;
    for (const auto& [n, name] : demos) {
      H5::Group demo = data.openGroup(name);
      for (const std::string& key : options_.state_keys) {
        use_next_obs_ = use_next_obs_ && key.rfind("obs/", 0) == 0 && demo.nameExists("next_obs") &&
                        demo.openGroup("next_obs").nameExists(key.substr(4));
      }
    }

    Dataset d;
    std::map<std::string, int64_t> episode_of_demo;
    std::vector<std::string> operator_of_demo;
    const std::map<std::string, std::vector<int64_t>> masks = MasksOf(root, demos);
    for (const auto& [n, name] : demos) {
      set_episode(n);
      H5::Group demo = data.openGroup(name);
      d.episodes.push_back(ReadDemo(demo, n, d.metadata, d.episodes.empty()));
      episode_of_demo[name] = n;
      operator_of_demo.push_back(OperatorOf(demo, name, n, masks));
      set_episode(std::nullopt);
    }
    // Operators by name, in order: numerically where every name is an integer.
    std::set<std::string> names(operator_of_demo.begin(), operator_of_demo.end());
    DatasetMetadata& m = d.metadata;
    m.operator_names.assign(names.begin(), names.end());
    const auto integer = [](const std::string& t) {
      return !t.empty() && t.size() < 19 && t.find_first_not_of("0123456789", t[0] == '-' ? 1 : 0) == std::string::npos &&
             t != "-";
    };
    if (std::all_of(m.operator_names.begin(), m.operator_names.end(), integer)) {
      std::sort(m.operator_names.begin(), m.operator_names.end(),
                [](const std::string& a, const std::string& b) { return std::stoll(a) < std::stoll(b); });
    }
    for (size_t i = 0; i < d.episodes.size(); ++i) {
      d.episodes[i].operator_id = static_cast<int>(
          std::find(m.operator_names.begin(), m.operator_names.end(), operator_of_demo[i]) - m.operator_names.begin());
    }
    m.world = kRobomimicWorldName;
    m.command_level = options_.command_keys.empty() ? "constant" : "imported";
    const std::string env_name = env_args.is_object() ? env_args.value("env_name", std::string("task")) : "task";
    m.task_names = {env_name};
    m.dt = Dt(env_args);
    m.masks = masks;
    m.world_config_json = nlohmann::json{{"source", source_},
                                         {"env_args", env_args},
                                         {"import", options_.ToJson()},
                                         {"next_states", use_next_obs_ ? "next_obs" : "following_step"}}
                              .dump();
    ValidateDataset(d, source_);
    return d;
  }

 private:
  nlohmann::json EnvArgs(H5::Group& data) {
    if (!data.attrExists("env_args")) return nullptr;
    const std::string text = ReadString(data, "env_args");
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "data.env_args"}, "is not JSON");
    return j;
  }

  double Dt(const nlohmann::json& env_args) const {
    if (options_.dt) return *options_.dt;
    if (env_args.is_object() && env_args.contains("env_kwargs") && env_args["env_kwargs"].is_object()) {
      const nlohmann::json& kwargs = env_args["env_kwargs"];
      if (kwargs.contains("control_freq") && kwargs["control_freq"].is_number() &&
          kwargs["control_freq"].get<double>() > 0) {
        return 1.0 / kwargs["control_freq"].get<double>();
      }
    }
    throw DatasetError(DatasetErrorKind::kMissingField, {source_, "data.env_args.env_kwargs.control_freq"},
                       "the file does not say the time step", "give the import its dt, in seconds");
  }

  std::map<std::string, std::vector<int64_t>> MasksOf(H5::Group& root,
                                                      const std::vector<std::pair<int64_t, std::string>>& demos) {
    std::map<std::string, int64_t> episode_of_demo;
    for (const auto& [n, name] : demos) episode_of_demo[name] = n;
    return hdf5::ReadMasks(*this, root, episode_of_demo);
  }

  // A (T, ...) array in the demo group as a dim x T matrix, dim the product of the rest.
  Eigen::MatrixXd ReadRows(H5::Group& demo, const std::string& key, std::optional<int64_t> t) {
    if (!demo.exists(key)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At(key), "is missing in this demo",
                         "check the key with h5ls -r, or name another state or command key");
    }
    return Guarded(key.c_str(), [&] {
      H5::DataSet set = demo.openDataSet(key);
      const H5T_class_t type = set.getTypeClass();
      if (type != H5T_FLOAT && type != H5T_INTEGER) {
        throw DatasetError(DatasetErrorKind::kCorrupted, At(key), "is not numeric");
      }
      H5::DataSpace space = set.getSpace();
      const int rank = space.getSimpleExtentNdims();
      if (rank < 1) throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(key), "expected an array (T, ...)");
      std::vector<hsize_t> dims(rank);
      space.getSimpleExtentDims(dims.data());
      int64_t dim = 1;
      for (int i = 1; i < rank; ++i) dim *= static_cast<int64_t>(dims[i]);
      if (t && static_cast<int64_t>(dims[0]) != *t) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(key),
                           "has " + std::to_string(dims[0]) + " steps, but actions has " + std::to_string(*t));
      }
      Charge(key.c_str(), static_cast<int64_t>(dims[0]), dim * static_cast<int64_t>(sizeof(double)));
      Eigen::MatrixXd values(dim, static_cast<Eigen::Index>(dims[0]));
      if (values.size() > 0) set.read(values.data(), H5::PredType::NATIVE_DOUBLE);
      return values;
    });
  }

  // The rows of several keys stacked; names per value on the first demo.
  Eigen::MatrixXd Stack(H5::Group& demo, const std::vector<std::string>& keys, int64_t t, NamedDimensions* names) {
    std::vector<Eigen::MatrixXd> parts;
    Eigen::Index dim = 0;
    for (const std::string& key : keys) {
      parts.push_back(ReadRows(demo, key, t));
      dim += parts.back().rows();
      if (names != nullptr) {
        for (Eigen::Index i = 0; i < parts.back().rows(); ++i) {
          names->names.push_back(parts.back().rows() == 1 ? BaseName(key) : BaseName(key) + "[" + std::to_string(i) + "]");
          names->units.push_back("");
        }
      }
    }
    Eigen::MatrixXd out(dim, t);
    Eigen::Index row = 0;
    for (const Eigen::MatrixXd& p : parts) {
      out.middleRows(row, p.rows()) = p;
      row += p.rows();
    }
    return out;
  }

  Episode ReadDemo(H5::Group& demo, int64_t n, DatasetMetadata& m, bool first) {
    Eigen::MatrixXd actions = ReadRows(demo, "actions", std::nullopt);
    const int64_t t = actions.cols();
    if (demo.attrExists("num_samples")) {
      const int64_t declared = ReadScalar<int64_t>(demo, "num_samples", H5::PredType::NATIVE_INT64);
      if (declared != t) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At("num_samples"),
                           "is " + std::to_string(declared) + ", but actions has " + std::to_string(t) + " steps");
      }
    }
    const auto names = [&](NamedDimensions* dims) { return first ? dims : nullptr; };
    const Eigen::MatrixXd states = Stack(demo, options_.state_keys, t, names(&m.state));
    Eigen::MatrixXd commands;
    if (options_.command_keys.empty()) {
      commands = Eigen::MatrixXd::Ones(1, t);
      if (first) {
        m.command.names = {"constant"};
        m.command.units = {""};
      }
    } else {
      commands = Stack(demo, options_.command_keys, t, names(&m.command));
    }
    if (first) {
      for (Eigen::Index i = 0; i < actions.rows(); ++i) {
        m.action.names.push_back("a[" + std::to_string(i) + "]");
        m.action.units.push_back("");
      }
    }
    Episode e;
    e.episode_id = n;
    e.task_id = 0;
    if (use_next_obs_) {
      std::vector<std::string> next_keys;
      for (const std::string& key : options_.state_keys) next_keys.push_back("next_obs/" + key.substr(4));
      e.states = states;
      e.next_states = Stack(demo, next_keys, t, nullptr);
      e.actions = std::move(actions);
      e.commands = std::move(commands);
    } else {
      if (t < 2) {
        throw DatasetError(DatasetErrorKind::kEmptyFile, At("actions"),
                           "one step, and without next_obs a transition needs the following step");
      }
      e.states = states.leftCols(t - 1);
      e.next_states = states.rightCols(t - 1);
      e.actions = actions.leftCols(t - 1);
      e.commands = commands.leftCols(t - 1);
    }
    e.steps.resize(e.states.cols());
    for (size_t i = 0; i < e.steps.size(); ++i) e.steps[i] = static_cast<int64_t>(i);
    e.phases.assign(e.states.cols(), 0);
    return e;
  }

  std::string OperatorOf(H5::Group& demo, const std::string& name, int64_t n,
                         const std::map<std::string, std::vector<int64_t>>& masks) {
    if (!options_.operator_attribute.empty()) {
      const char* attribute = options_.operator_attribute.c_str();
      RequireAttribute(demo, attribute);
      const H5T_class_t type = demo.openAttribute(attribute).getTypeClass();
      if (type == H5T_STRING) return ReadString(demo, attribute);
      if (type == H5T_INTEGER) return std::to_string(ReadScalar<int64_t>(demo, attribute, H5::PredType::NATIVE_INT64));
      throw DatasetError(DatasetErrorKind::kCorrupted, At(attribute), "an operator attribute must be a string or an integer");
    }
    if (!options_.operator_map.empty()) {
      const auto it = options_.operator_map.find(name);
      if (it == options_.operator_map.end()) {
        throw DatasetError(DatasetErrorKind::kMissingField, At("operator"),
                           "the operator map does not name " + name, "add it to the map");
      }
      return it->second;
    }
    if (!options_.operator_mask_contains.empty()) {
      std::vector<std::string> found;
      for (const auto& [mask, members] : masks) {
        if (mask.find(options_.operator_mask_contains) != std::string::npos &&
            std::find(members.begin(), members.end(), n) != members.end()) {
          found.push_back(mask);
        }
      }
      if (found.size() != 1) {
        throw DatasetError(DatasetErrorKind::kMissingField, At("mask"),
                           name + " is in " + std::to_string(found.size()) + " masks containing '" +
                               options_.operator_mask_contains + "', but must be in exactly one");
      }
      return found.front();
    }
    return "operator0";
  }

  const RobomimicImport& options_;
  bool use_next_obs_ = false;
};

}  // namespace

nlohmann::json RobomimicImport::ToJson() const {
  nlohmann::json j = {{"state_keys", state_keys}, {"command_keys", command_keys}};
  if (!operator_attribute.empty()) j["operator_attribute"] = operator_attribute;
  if (!operator_map.empty()) j["operator_map"] = operator_map;
  if (!operator_mask_contains.empty()) j["operator_mask_contains"] = operator_mask_contains;
  if (dt) j["dt"] = *dt;
  return j;
}

void SetOperatorSource(RobomimicImport* options, const std::string& text) {
  if (text.rfind("mask:", 0) == 0) {
    options->operator_mask_contains = text.substr(5);
    if (options->operator_mask_contains.empty()) {
      throw std::invalid_argument("operator source 'mask:' needs a text, e.g. mask:operator");
    }
  } else if (text.empty()) {
    throw std::invalid_argument("operator source is empty: name a demo attribute, or mask:TEXT");
  } else {
    options->operator_attribute = text;
  }
}

Dataset ImportRobomimic(const std::filesystem::path& path, const RobomimicImport& options) {
  if (options.state_keys.empty()) throw std::invalid_argument("ImportRobomimic: name at least one state key");
  const int sources = !options.operator_attribute.empty() + !options.operator_map.empty() +
                      !options.operator_mask_contains.empty();
  if (sources > 1) throw std::invalid_argument("ImportRobomimic: say where operators come from once");
  if (options.dt && !(*options.dt > 0.0)) throw std::invalid_argument("ImportRobomimic: dt must be positive");
  hdf5::SilenceHdf5();
  const std::string source = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw DatasetError(DatasetErrorKind::kIo, {source}, "no such file");
  const auto size = static_cast<int64_t>(std::filesystem::file_size(path, error));
  if (size == 0) throw DatasetError(DatasetErrorKind::kEmptyFile, {source}, "the file is empty");
  return hdf5::GuardedRead({source}, size, [&] {
    try {
      return Importer(source, size, options).Import();
    } catch (const H5::Exception& e) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source}, "HDF5 read failed: " + e.getDetailMsg());
    }
  });
}

}  // namespace hpn
