#include "option_values.h"

namespace hpn::worlds::internal {

nlohmann::json PickOptions(const nlohmann::json& config, std::initializer_list<const char*> keys) {
  nlohmann::json options = nlohmann::json::object();
  if (!config.is_object()) return options;
  for (const char* key : keys) {
    if (config.contains(key)) options[key] = config.at(key);
  }
  return options;
}

}  // namespace hpn::worlds::internal
