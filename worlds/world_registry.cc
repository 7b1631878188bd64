#include "hpn/worlds/world_registry.h"

#include <cmath>
#include <deque>
#include <mutex>

#include "builtin_worlds.h"
#include "hpn/internal/check.h"

namespace hpn::worlds {

namespace {

constexpr const char* kFunction = "MakeWorld";

const char* KindName(OptionKind kind) {
  switch (kind) {
    case OptionKind::kInt: return "an integer";
    case OptionKind::kDouble: return "a number";
    case OptionKind::kString: return "a string";
    case OptionKind::kText: return "a text";
  }
  return "?";
}

bool HasKind(const nlohmann::json& value, OptionKind kind) {
  switch (kind) {
    case OptionKind::kInt: return value.is_number_integer();
    case OptionKind::kDouble: return value.is_number() && std::isfinite(value.get<double>());
    case OptionKind::kString:
    case OptionKind::kText: return value.is_string();
  }
  return false;
}

// Built-in types first; others as programs register them. A deque: FindWorldType's
// references stay valid as types are added (none is ever removed).
struct Registry {
  std::mutex mutex;
  std::deque<WorldType> types;
};

void Add(std::deque<WorldType>& types, WorldType type) {
  if (type.name.empty() || !type.make) {
    hpn::internal::ThrowInvalidArgument("RegisterWorld", "type", "needs a name and a make function.");
  }
  for (size_t i = 0; i < type.options.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (type.options[i].key == type.options[j].key || type.options[i].flag == type.options[j].flag) {
        hpn::internal::ThrowInvalidArgument("RegisterWorld", "options",
                                            "name key '" + type.options[i].key + "' or flag '" + type.options[i].flag +
                                                "' twice.");
      }
    }
  }
  for (const WorldType& t : types) {
    if (t.name == type.name) {
      hpn::internal::ThrowInvalidArgument("RegisterWorld", "name", "'" + type.name + "' is registered already.");
    }
    for (const WorldOption& theirs : t.options) {
      for (const WorldOption& ours : type.options) {
        if (theirs.flag == ours.flag && theirs.kind != ours.kind) {
          hpn::internal::ThrowInvalidArgument("RegisterWorld", "options",
                                              "give option flag '" + ours.flag + "' " + KindName(ours.kind) +
                                                  ", but world '" + t.name + "' takes " + KindName(theirs.kind) +
                                                  " there.");
        }
      }
    }
  }
  types.push_back(std::move(type));
}

Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    for (WorldType type : {internal::Arm7WorldType(), internal::StackWorldType(), internal::RobomimicWorldType()}) {
      Add(r->types, std::move(type));
    }
    return r;
  }();
  return *registry;
}

std::string OptionKeys(const WorldType& type) {
  std::string keys;
  for (const WorldOption& o : type.options) keys += (keys.empty() ? "" : ", ") + o.key;
  return keys.empty() ? "none" : keys;
}

void CheckOptions(const WorldType& type, const nlohmann::json& options) {
  if (!options.is_object() && !options.is_null()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "options", "must be a JSON object of option values.");
  }
  if (options.is_null()) return;
  for (const auto& [key, value] : options.items()) {
    const WorldOption* option = nullptr;
    for (const WorldOption& o : type.options) option = o.key == key ? &o : option;
    if (option == nullptr) {
      hpn::internal::ThrowInvalidArgument(kFunction, key,
                                          "is not an option of world '" + type.name + "' (its options: " +
                                              OptionKeys(type) + ").");
    }
    if (!HasKind(value, option->kind)) {
      hpn::internal::ThrowInvalidArgument(kFunction, key, "is " + value.dump() + ", but must be " +
                                                              KindName(option->kind) + ".");
    }
  }
}

}  // namespace

std::vector<WorldOption> SizeOptions() {
  return {{"num_operators", "operators", "number of operators K", OptionKind::kInt},
          {"num_tasks", "tasks", "number of tasks", OptionKind::kInt},
          {"episodes_per_operator_task", "episodes", "episodes per (operator, task) pair", OptionKind::kInt},
          {"steps_per_episode", "steps", "steps per episode", OptionKind::kInt}};
}

void RegisterWorld(WorldType type) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  Add(r.types, std::move(type));
}

std::vector<std::string> WorldNames() {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const WorldType& t : r.types) names.push_back(t.name);
  return names;
}

std::string WorldNameList() {
  const std::vector<std::string> names = WorldNames();
  std::string list;
  for (size_t i = 0; i < names.size(); ++i) {
    list += names[i];
    if (i + 2 < names.size()) list += ", ";
    else if (i + 2 == names.size()) list += " or ";
  }
  return list;
}

const WorldType& FindWorldType(std::string_view name) {
  Registry& r = TheRegistry();
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    for (const WorldType& t : r.types) {
      if (t.name == name) return t;
    }
  }
  hpn::internal::ThrowInvalidArgument("FindWorldType", "world",
                                      "is '" + std::string(name) + "', but must be " + WorldNameList() + ".");
}

std::unique_ptr<World> MakeWorld(std::string_view name, const nlohmann::json& options) {
  const WorldType& type = FindWorldType(name);
  CheckOptions(type, options);
  return type.make(options.is_null() ? nlohmann::json::object() : options);
}

std::unique_ptr<World> WorldOfDataset(const DatasetMetadata& metadata) {
  const WorldType& type = FindWorldType(metadata.world);
  return type.of_dataset ? type.of_dataset(metadata) : type.make(nlohmann::json::object());
}

std::unique_ptr<models::ObservationModel> SceneOfDataset(const DatasetMetadata& metadata,
                                                         const models::RenderOptions& options) {
  std::unique_ptr<models::ObservationModel> scene = WorldOfDataset(metadata)->Scene(options);
  if (!scene) {
    hpn::internal::ThrowInvalidArgument("SceneOfDataset", "world",
                                        "is '" + metadata.world + "', which has no camera scene to render.");
  }
  return scene;
}

}  // namespace hpn::worlds
