#include "metadata_json.h"

#include <limits>
#include <utility>

#include "hpn/error.h"
#include "hpn/internal/json_field.h"

namespace hpn::internal {

nlohmann::json MetadataToJson(const DatasetMetadata& m) {
  nlohmann::json j = {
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
  if (!m.masks.empty()) j["masks"] = m.masks;
  return j;
}

namespace {

template <typename T>
T Get(const nlohmann::json& json, const char* key, const std::string& source) {
  return GetJsonField<T>(json, key, source, "metadata");
}

// An integer field in T's range. get<T>() would cast a JSON float such as 1e30 to T,
// which is undefined behaviour beyond T's range, so only JSON integers are taken.
template <typename T>
T GetInteger(const nlohmann::json& json, const char* key, const std::string& source) {
  const auto value = Get<nlohmann::json>(json, key, source);
  if (value.is_number_unsigned() && std::in_range<T>(value.get<uint64_t>())) {
    return static_cast<T>(value.get<uint64_t>());
  }
  if (value.is_number_integer() && std::in_range<T>(value.get<int64_t>())) {
    return static_cast<T>(value.get<int64_t>());
  }
  throw DatasetError(DatasetErrorKind::kCorrupted, {source, std::string("metadata.") + key},
                     value.dump() + " is not an integer in [" +
                         std::to_string(std::numeric_limits<T>::min()) + ", " +
                         std::to_string(std::numeric_limits<T>::max()) + "]");
}

}  // namespace

DatasetMetadata MetadataFromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object()) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "metadata"},
                       "the metadata is not a JSON object");
  }
  using Names = std::vector<std::string>;
  DatasetMetadata m;
  m.format_version = GetInteger<int>(json, "format_version", source);
  m.world = Get<std::string>(json, "world", source);
  m.seed = GetInteger<uint64_t>(json, "seed", source);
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
  if (json.contains("masks")) m.masks = Get<std::map<std::string, std::vector<int64_t>>>(json, "masks", source);
  return m;
}

std::vector<std::optional<int>> TaskWaypointCounts(const std::string& world_config_json) {
  std::vector<std::optional<int>> counts;
  const nlohmann::json config = nlohmann::json::parse(world_config_json, nullptr, false);
  if (config.is_discarded() || !config.is_object()) return counts;
  const auto tasks = config.find("tasks");
  if (tasks == config.end() || !tasks->is_array()) return counts;
  for (const nlohmann::json& task : *tasks) {
    const bool has = task.is_object() && task.contains("waypoints") && task.at("waypoints").is_array();
    counts.push_back(has ? std::optional<int>(static_cast<int>(task.at("waypoints").size()))
                         : std::nullopt);
  }
  return counts;
}

}  // namespace hpn::internal
