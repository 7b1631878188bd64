// Private: DatasetMetadata <-> JSON, shared by the CSV reader/writer and reports, and
// the few facts about file contents the dataset readers share.
#ifndef HPN_SRC_METADATA_JSON_H_
#define HPN_SRC_METADATA_JSON_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/dataset_io.h"

namespace hpn::internal {

nlohmann::json MetadataToJson(const DatasetMetadata& metadata);

// Throws DatasetError (kMissingField / kCorrupted) naming `source` and the key.
DatasetMetadata MetadataFromJson(const nlohmann::json& json, const std::string& source);

// How many waypoints each task of a world configuration has, by task id, as arm7
// records them (world_config = {"tasks": [{"waypoints": [[...], ...]}, ...]}). An entry
// is empty where the configuration does not say; the whole vector is empty for a
// configuration that is not JSON or has no "tasks" array (other worlds, hand-made files).
std::vector<std::optional<int>> TaskWaypointCounts(const std::string& world_config_json);

// The first line of an hpn CSV dataset starts with this; the version number follows.
inline constexpr std::string_view kCsvDatasetMagic = "# hpn.dataset format_version=";

// Throws DatasetError (kWrongFormat) when `path` holds JSON (an hpn model file, say)
// rather than a dataset; returns if it does not or cannot be read (the reader then says
// why).
void RefuseModelFile(const std::filesystem::path& path);

// The dataset format `path`'s extension names; for a name that names none, a model file
// is said to be one (RefuseModelFile) before DatasetFormatFromPath's error propagates.
DatasetFormat DatasetFormatOfInput(const std::filesystem::path& path);

}  // namespace hpn::internal

#endif  // HPN_SRC_METADATA_JSON_H_
