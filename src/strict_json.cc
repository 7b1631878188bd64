#include "hpn/internal/strict_json.h"

#include <set>
#include <vector>

#include "hpn/error.h"

namespace hpn::internal {

nlohmann::json ParseJsonRefusingRepeatedKeys(const std::string& text, const std::string& source) {
  // One entry per object being parsed: the keys seen in it, and the current one.
  struct OpenObject {
    std::set<std::string> keys;
    std::string key;
  };
  std::vector<OpenObject> open;
  std::string repeated;  // the first repeated key's path
  const auto path_to = [&open](const std::string& key) {
    std::string path;
    for (size_t i = 0; i + 1 < open.size(); ++i) path += open[i].key + ".";
    return path + key;
  };
  const nlohmann::json::parser_callback_t watch = [&](int, nlohmann::json::parse_event_t event,
                                                       nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      open.emplace_back();
    } else if (event == Event::object_end) {
      open.pop_back();
    } else if (event == Event::key) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!open.back().keys.insert(key).second && repeated.empty()) repeated = path_to(key);
      open.back().key = key;
    }
    return true;
  };
  nlohmann::json value = nlohmann::json::parse(text, watch, /*allow_exceptions=*/false);
  if (!repeated.empty() && !value.is_discarded()) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, repeated},
                       "the key appears more than once in its object, and only one value can be meant",
                       "keep one of them");
  }
  return value;
}

std::string JsonLibraryMessage(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  // "[json.exception.<kind>.<id>] <message>"
  if (what.rfind("[json.exception.", 0) == 0) {
    const size_t end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

}  // namespace hpn::internal
