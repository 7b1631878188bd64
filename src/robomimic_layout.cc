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

void HardLink(hid_t from, const char* target, hid_t to, const char* name) {
  Check(H5Lcreate_hard(from, target, to, name, H5P_DEFAULT, H5P_DEFAULT), std::string("link ") + name);
}

}  // namespace

void WriteRobomimicView(hid_t data, const Dataset& dataset) {
  WriteStringAttribute(data, "env_args", EnvArgs(dataset.metadata));
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    const Episode& e = dataset.episodes[i];
    const std::string name = "demo_" + std::to_string(i);
    const Handle demo(H5Gopen2(data, name.c_str(), H5P_DEFAULT), "open group " + name);
    const auto t = static_cast<size_t>(e.num_transitions());
    WriteVector(demo.id(), "rewards", std::vector<double>(t, 0.0), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    std::vector<int64_t> dones(t, 0);
    dones.back() = 1;
    WriteVector(demo.id(), "dones", dones, H5T_STD_I64LE, H5T_NATIVE_INT64);
    const Handle obs = OpenOrCreateGroup(demo.id(), "obs");
    HardLink(demo.id(), "states", obs.id(), "state");
    const Handle next_obs = OpenOrCreateGroup(demo.id(), "next_obs");
    HardLink(demo.id(), "next_states", next_obs.id(), "state");
  }
}

void WriteMasks(hid_t root, const Dataset& dataset) {
  if (dataset.metadata.masks.empty()) return;
  std::map<int64_t, std::string> demo_of;
  for (size_t i = 0; i < dataset.episodes.size(); ++i) demo_of[dataset.episodes[i].episode_id] = "demo_" + std::to_string(i);
  const Handle masks = CreateGroup(root, "mask");
  for (const auto& [name, members] : dataset.metadata.masks) {
    size_t width = 1;
    for (const int64_t id : members) width = std::max(width, demo_of.at(id).size());
    std::vector<char> packed(members.size() * width, '\0');
    for (size_t j = 0; j < members.size(); ++j) demo_of.at(members[j]).copy(packed.data() + j * width, width);
    const Handle type(H5Tcopy(H5T_C_S1), "copy the string type");
    Check(H5Tset_size(type.id(), width), "set the string type's size");
    WriteArray(masks.id(), name.c_str(), packed.data(), members.size(), type.id(), type.id());
  }
}

std::map<std::string, std::vector<int64_t>> ReadMasks(FieldReader& reader, H5::Group& root,
                                                      const std::map<std::string, int64_t>& episode_of_demo) {
  std::map<std::string, std::vector<int64_t>> out;
  reader.Note("mask");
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
