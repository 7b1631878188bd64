// Private: DatasetMetadata <-> JSON, shared by the CSV reader/writer and reports.
#ifndef HPN_SRC_METADATA_JSON_H_
#define HPN_SRC_METADATA_JSON_H_

#include <string>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"

namespace hpn::internal {

nlohmann::json MetadataToJson(const DatasetMetadata& metadata);

// Throws DatasetError (kMissingField / kCorrupted) naming `source` and the key.
DatasetMetadata MetadataFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace hpn::internal

#endif  // HPN_SRC_METADATA_JSON_H_
