// hpn/internal/strict_json.h: JSON text parsed as hpn's readers need it: a key repeated
// within one object is refused, not resolved silently (nlohmann keeps the last: a model
// file with "state_dim": -1, ..., "state_dim": 7 would read as 7, whichever one the
// person who edited it meant).
#ifndef HPN_INTERNAL_STRICT_JSON_H_
#define HPN_INTERNAL_STRICT_JSON_H_

#include <string>

#include <nlohmann/json.hpp>

namespace hpn::internal {

// The parsed value, or a discarded one (is_discarded()) for text that is not JSON.
// Throws DatasetError (kCorrupted) naming `source` and the repeated key's path
// ("training.config.seed") for a repeated key.
nlohmann::json ParseJsonRefusingRepeatedKeys(const std::string& text, const std::string& source);

// A JSON library error's message without the library's own tag: "type must be number,
// but is string", not "[json.exception.type_error.302] type must be ...".
std::string JsonLibraryMessage(const nlohmann::json::exception& e);

}  // namespace hpn::internal

#endif  // HPN_INTERNAL_STRICT_JSON_H_
