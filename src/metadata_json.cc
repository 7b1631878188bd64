#include "metadata_json.h"

#include "hpn/error.h"
#include "hpn/internal/json_field.h"

namespace hpn::internal {

nlohmann::json MetadataToJson(const DatasetMetadata& m) {
  return {
      {"format_version", m.format_version},
      {"world", m.world},
      {"seed", m.seed},
      {"dt", m.dt},
      {"command_level", m.command_level},
      {"state_names", m.state.names},
      {"state_units", m.state.units},
      {"action_names", m.action.names},
      {"action_units", m.action.units},
      {"command_names", m.command.names},
      {"command_units", m.command.units},
      {"operator_names", m.operator_names},
      {"task_names", m.task_names},
      {"world_config", m.world_config_json},
  };
}

namespace {

template <typename T>
T Get(const nlohmann::json& json, const char* key, const std::string& source) {
  return GetJsonField<T>(json, key, source, "metadata");
}

}  // namespace

DatasetMetadata MetadataFromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object()) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "metadata"},
                       "the metadata is not a JSON object");
  }
  using Names = std::vector<std::string>;
  DatasetMetadata m;
  m.format_version = Get<int>(json, "format_version", source);
  m.world = Get<std::string>(json, "world", source);
  m.seed = Get<uint64_t>(json, "seed", source);
  m.dt = Get<double>(json, "dt", source);
  m.command_level = Get<std::string>(json, "command_level", source);
  m.state.names = Get<Names>(json, "state_names", source);
  m.state.units = Get<Names>(json, "state_units", source);
  m.action.names = Get<Names>(json, "action_names", source);
  m.action.units = Get<Names>(json, "action_units", source);
  m.command.names = Get<Names>(json, "command_names", source);
  m.command.units = Get<Names>(json, "command_units", source);
  m.operator_names = Get<Names>(json, "operator_names", source);
  m.task_names = Get<Names>(json, "task_names", source);
  m.world_config_json = Get<std::string>(json, "world_config", source);
  return m;
}

}  // namespace hpn::internal
