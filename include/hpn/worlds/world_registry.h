// hpn/worlds/world_registry.h: worlds by name, the one place hpn tells them apart.
//
// Each world type registers its name, its option table and how to make it; the CLI's
// world flags (`hpn generate --world W --FLAG VALUE`), Python's keyword arguments
// (`hpn.generate(W, flag_name=VALUE)`) and the studies' StudyWorldOptions all read the
// same table and the same factory. Built in: arm7 (the embedded default), stack (MuJoCo,
// contact) and robomimic (imported data: metadata only). A program adds its own world
// with one call:
//
//   hpn::worlds::RegisterWorld({.name = "planar2", .summary = "a 2-link planar arm",
//                               .options = {{"num_operators", "operators", "operators K", kInt}},
//                               .make = [](const nlohmann::json& o) { return MakePlanar(o); }});
//   auto w = hpn::worlds::MakeWorld("planar2", {{"num_operators", 3}});
#ifndef HPN_WORLDS_WORLD_REGISTRY_H_
#define HPN_WORLDS_WORLD_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/worlds/world.h"

namespace hpn::worlds {

// One knob of a world. kText is a text the front ends read from the file a user names
// (stack's MJCF scene).
enum class OptionKind { kInt, kDouble, kString, kText };

struct WorldOption {
  std::string key;   // in the options JSON: "num_operators"
  std::string flag;  // the CLI's --operators; Python's keyword is the flag with '_' for '-'
  std::string help;
  OptionKind kind = OptionKind::kDouble;
};

// The four size options every generating world has (num_operators, num_tasks,
// episodes_per_operator_task, steps_per_episode; flags --operators, --tasks, --episodes,
// --steps), the keys WorldSizes::ToJson writes.
std::vector<WorldOption> SizeOptions();

struct WorldType {
  std::string name;
  std::string summary;  // one line, for --help
  std::vector<WorldOption> options;
  // The options of its small world, for tests and --quick runs (seconds, not minutes).
  nlohmann::json quick_options = nlohmann::json::object();
  // The world of these options (keys of `options` only, each of its kind: MakeWorld
  // checks them first); a key left out keeps the world's default.
  std::function<std::unique_ptr<World>(const nlohmann::json& options)> make;
  // The world a dataset of this type records (metadata.world_config_json), drawn as it
  // was: its seed's operators and tasks. Unset: make({}), the world at its defaults.
  std::function<std::unique_ptr<World>(const DatasetMetadata& metadata)> of_dataset;
};

// Adds a world type. Throws std::invalid_argument for a name already taken, a type
// without `make`, an option key or flag it names twice, or an option whose flag another
// world gives another kind.
void RegisterWorld(WorldType type);
// The registered names, in registration order (the built-in ones first).
std::vector<std::string> WorldNames();
// The type named `name`. Throws std::invalid_argument naming the known worlds.
const WorldType& FindWorldType(std::string_view name);

// The world `name` with `options` over its defaults. Throws std::invalid_argument for an
// unknown world, an option it does not have (naming its options) or a value of the
// wrong kind, and what the world's own checks throw for a bad value.
std::unique_ptr<World> MakeWorld(std::string_view name, const nlohmann::json& options = nlohmann::json::object());
// The world a dataset was drawn from (metadata.world). Throws std::invalid_argument for
// a world the registry does not know.
std::unique_ptr<World> WorldOfDataset(const DatasetMetadata& metadata);
// The camera scene of a dataset's world. Throws std::invalid_argument when it has none.
std::unique_ptr<models::ObservationModel> SceneOfDataset(const DatasetMetadata& metadata,
                                                         const models::RenderOptions& options);

// "arm7, stack or robomimic": the names, for messages.
std::string WorldNameList();

}  // namespace hpn::worlds

#endif  // HPN_WORLDS_WORLD_REGISTRY_H_
