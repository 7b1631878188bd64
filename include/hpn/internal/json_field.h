// hpn/internal/json_field.h: reading a required field of a JSON object from a file,
// with a DatasetError that names the file and the field when it is absent or mistyped.
#ifndef HPN_INTERNAL_JSON_FIELD_H_
#define HPN_INTERNAL_JSON_FIELD_H_

#include <string>

#include <nlohmann/json.hpp>

#include "hpn/error.h"
#include "hpn/internal/strict_json.h"

namespace hpn::internal {

template <typename T>
T GetJsonField(const nlohmann::json& json, const std::string& key, const std::string& source,
               const std::string& prefix = "") {
  const std::string field = prefix.empty() ? key : prefix + "." + key;
  if (!json.is_object() || !json.contains(key)) {
    throw DatasetError(DatasetErrorKind::kMissingField, {source, field}, "the field is missing");
  }
  try {
    return json.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, field},
                       "the value has the wrong type: " + JsonLibraryMessage(e));
  }
}

}  // namespace hpn::internal

#endif  // HPN_INTERNAL_JSON_FIELD_H_
