// robomimic: a world of imported demonstrations (hpn/robomimic_import.h). It has the
// variables its dataset names and nothing to generate, render or run.
#include "builtin_worlds.h"
#include "hpn/internal/check.h"
#include "hpn/robomimic_import.h"

namespace hpn::worlds {

namespace {

// A function's static: a program's own static initialisers may register worlds first.
const std::string& Name() {
  static const std::string name = kRobomimicWorldName;
  return name;
}

class Robomimic final : public World {
 public:
  explicit Robomimic(DatasetMetadata metadata) : metadata_(std::move(metadata)) {}

  const std::string& name() const override { return Name(); }
  Variables variables() const override { return VariablesOf(metadata_); }
  WorldSizes sizes() const override { return {metadata_.num_operators(), metadata_.num_tasks(), 0, 0}; }
  nlohmann::json options() const override { return nlohmann::json::object(); }
  nlohmann::json ReportJson() const override { return {{"command_level", metadata_.command_level}}; }
  Dataset Generate(uint64_t) const override {
    hpn::internal::ThrowInvalidArgument("Generate", "world",
                                        "is robomimic, a world of imported demonstrations: it has none to generate "
                                        "(import a robomimic file instead).");
  }

 private:
  DatasetMetadata metadata_;
};

}  // namespace

namespace internal {

WorldType RobomimicWorldType() {
  WorldType t;
  t.name = Name();
  t.summary = "demonstrations imported from a robomimic file (metadata only: nothing to generate)";
  t.make = [](const nlohmann::json&) {
    DatasetMetadata m;
    m.world = Name();
    return std::make_unique<Robomimic>(std::move(m));
  };
  t.of_dataset = [](const DatasetMetadata& metadata) { return std::make_unique<Robomimic>(metadata); };
  return t;
}

}  // namespace internal

}  // namespace hpn::worlds
