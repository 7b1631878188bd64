#include "option_values.h"

namespace hpn::worlds::internal {

nlohmann::json PickOptions(const nlohmann::json& config, const std::vector<std::string>& keys) {
  nlohmann::json options = nlohmann::json::object();
  if (!config.is_object()) return options;
  for (const std::string& key : keys) {
    if (config.contains(key)) options[key] = config.at(key);
  }
  return options;
}

}  // namespace hpn::worlds::internal
