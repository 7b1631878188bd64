#include "robomimic_layout.h"

#include <nlohmann/json.hpp>

#include "hpn/error.h"

namespace hpn::hdf5 {

namespace {

std::string EnvArgs(const DatasetMetadata& m) {
  const nlohmann::json config = nlohmann::json::parse(m.world_config_json, nullptr, false);
  if (config.is_object() && config.contains("env_args")) {
    const nlohmann::json& own = config["env_args"];
    return own.is_string() ? own.get<std::string>() : own.dump();
  }
  return nlohmann::json{{"env_name", "hpn." + m.world},
                        {"type", nullptr},
                        {"env_kwargs", config.is_object() ? config : nlohmann::json::object()}}
      .dump();
}

void HardLink(H5::Group& from, const char* target, H5::Group& to, const char* name) {
  if (H5Lcreate_hard(from.getId(), target, to.getId(), name, H5P_DEFAULT, H5P_DEFAULT) < 0) {
    throw H5::GroupIException("HardLink", std::string("cannot link ") + name);
  }
}

H5::Group OpenOrCreate(H5::Group& parent, const char* name) {
  return parent.nameExists(name) ? parent.openGroup(name) : CreateUntimedGroup(parent, name);
}

}  // namespace

void WriteRobomimicView(H5::Group& data, const Dataset& dataset) {
  WriteStringAttribute(data, "env_args", EnvArgs(dataset.metadata));
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    const Episode& e = dataset.episodes[i];
    H5::Group demo = data.openGroup("demo_" + std::to_string(i));
    const auto t = static_cast<size_t>(e.num_transitions());
    WriteVector(demo, "rewards", std::vector<double>(t, 0.0), H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE);
    std::vector<int64_t> dones(t, 0);
    dones.back() = 1;
    WriteVector(demo, "dones", dones, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64);
    H5::Group obs = OpenOrCreate(demo, "obs");
    HardLink(demo, "states", obs, "state");
    H5::Group next_obs = OpenOrCreate(demo, "next_obs");
    HardLink(demo, "next_states", next_obs, "state");
  }
}

void WriteMasks(H5::Group& root, const Dataset& dataset) {
  if (dataset.metadata.masks.empty()) return;
  std::map<int64_t, std::string> demo_of;
  for (size_t i = 0; i < dataset.episodes.size(); ++i) demo_of[dataset.episodes[i].episode_id] = "demo_" + std::to_string(i);
  H5::Group masks = CreateUntimedGroup(root, "mask");
  for (const auto& [name, members] : dataset.metadata.masks) {
    size_t width = 1;
    for (const int64_t id : members) width = std::max(width, demo_of.at(id).size());
    std::vector<char> packed(members.size() * width, '\0');
    for (size_t j = 0; j < members.size(); ++j) demo_of.at(members[j]).copy(packed.data() + j * width, width);
    const H5::StrType type(H5::PredType::C_S1, width);
    const hsize_t size = members.size();
    H5::DataSet set = masks.createDataSet(name, type, H5::DataSpace(1, &size), UntimedDatasetProperties());
    if (size > 0) set.write(packed.data(), type);
  }
}

std::map<std::string, std::vector<int64_t>> ReadMasks(FieldReader& reader, H5::Group& root,
                                                      const std::map<std::string, int64_t>& episode_of_demo) {
  std::map<std::string, std::vector<int64_t>> out;
  if (!root.nameExists("mask")) return out;
  H5::Group masks = root.openGroup("mask");
  for (hsize_t i = 0; i < masks.getNumObjs(); ++i) {
    const std::string name = masks.getObjnameByIdx(i);
    const std::string field = "mask/" + name;
    const std::vector<std::string> demos = reader.Guarded(field.c_str(), [&] {
      H5::DataSet set = masks.openDataSet(name);
      H5::DataSpace space = set.getSpace();
      if (set.getTypeClass() != H5T_STRING || space.getSimpleExtentNdims() != 1) {
        throw DatasetError(DatasetErrorKind::kCorrupted, reader.At(field), "expected a 1-D array of demo names");
      }
      hsize_t count = 0;
      space.getSimpleExtentDims(&count);
      std::vector<std::string> names;
      const H5::StrType file_type = set.getStrType();
      if (file_type.isVariableStr()) {
        reader.Charge(field.c_str(), static_cast<int64_t>(count), static_cast<int64_t>(sizeof(char*)));
        H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
        type.setCset(file_type.getCset());
        std::vector<char*> pointers(count, nullptr);
        if (count > 0) set.read(pointers.data(), type);
        for (const char* p : pointers) names.emplace_back(p ? p : "");
        if (count > 0) H5Dvlen_reclaim(type.getId(), space.getId(), H5P_DEFAULT, pointers.data());
      } else {
        const size_t width = file_type.getSize();
        reader.Charge(field.c_str(), static_cast<int64_t>(count), static_cast<int64_t>(width));
        std::vector<char> packed(count * width);
        H5::StrType type(H5::PredType::C_S1, width);
        type.setCset(file_type.getCset());
        type.setStrpad(file_type.getStrpad());  // numpy's "S" arrays are null-padded, not terminated
        if (count > 0) set.read(packed.data(), type);
        for (hsize_t j = 0; j < count; ++j) {
          std::string s(packed.data() + j * width, width);
          s = s.substr(0, s.find('\0'));
          if (file_type.getStrpad() == H5T_STR_SPACEPAD) s.erase(s.find_last_not_of(' ') + 1);
          names.push_back(s);
        }
      }
      return names;
    });
    std::vector<int64_t>& ids = out[name];
    for (const std::string& demo : demos) {
      const auto it = episode_of_demo.find(demo);
      if (it == episode_of_demo.end()) {
        throw DatasetError(DatasetErrorKind::kUnknownId, reader.At(field),
                           "names '" + demo + "', which is not a demo group of /data");
      }
      ids.push_back(it->second);
    }
  }
  return out;
}

}  // namespace hpn::hdf5
