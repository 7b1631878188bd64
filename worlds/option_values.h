// Reading a world's options JSON, whose keys and kinds MakeWorld has checked against
// its table, into the world's typed options.
#ifndef HPN_WORLDS_OPTION_VALUES_H_
#define HPN_WORLDS_OPTION_VALUES_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/argument_error.h"
#include "hpn/internal/check.h"

namespace hpn::worlds::internal {

// target = options[key] when the key is given.
template <typename T>
void ReadOption(const nlohmann::json& options, const char* key, T& target) {
  if (options.contains(key)) target = options.at(key).get<T>();
}

// The size options (SizeOptions) into a world's options struct of the same field names.
template <typename WorldOptions>
void ReadSizes(const nlohmann::json& options, WorldOptions& o) {
  ReadOption(options, "num_operators", o.num_operators);
  ReadOption(options, "num_tasks", o.num_tasks);
  ReadOption(options, "episodes_per_operator_task", o.episodes_per_operator_task);
  ReadOption(options, "steps_per_episode", o.steps_per_episode);
}

template <typename T>
std::optional<T> OptionalOption(const nlohmann::json& options, const char* key) {
  if (!options.contains(key)) return std::nullopt;
  return options.at(key).get<T>();
}

// The enum option `key` parsed by `parse` (ParseCommandLevel, ...), when given; a name
// it does not know is reported against the key, as every other option's error is.
template <typename Parse>
auto ParseOption(const nlohmann::json& options, const char* key, Parse&& parse)
    -> std::optional<decltype(parse(std::string_view()))> {
  if (!options.contains(key)) return std::nullopt;
  const std::string name = options.at(key).get<std::string>();
  try {
    return parse(name);
  } catch (const ArgumentError& e) {
    hpn::internal::ThrowInvalidArgument("MakeWorld", key, e.detail());
  }
}

// The keys of `config` (a dataset's world_config) that are options of a world: what a
// dataset says of the options it was generated with.
nlohmann::json PickOptions(const nlohmann::json& config, const std::vector<std::string>& keys);

}  // namespace hpn::worlds::internal

#endif  // HPN_WORLDS_OPTION_VALUES_H_
