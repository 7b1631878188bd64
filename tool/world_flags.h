// --world W and every registered world's options as flags (hpn/worlds/world_registry.h),
// shared by `hpn generate` and `hpn demo`: a flag is an option of one world or more
// (--operators of all, --waypoints of arm7, --mjcf of stack), and one given for a world
// that lacks it is refused. arm7's difficulty is its options preset, habit-preset and
// each knob: the world applies them in that order, whatever their order on the line.
#ifndef HPN_TOOL_WORLD_FLAGS_H_
#define HPN_TOOL_WORLD_FLAGS_H_

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flags.h"
#include "hpn/worlds/world_registry.h"

namespace hpn::cli {

class WorldFlags {
 public:
  explicit WorldFlags(std::string default_world = "arm7") : world_(std::move(default_world)) {}

  // --world and one flag per option flag of any registered world.
  void Add(Flags& flags);
  const std::string& world() const { return world_; }
  // The options the flags give for the chosen world (files of text options read); a
  // UsageError for an unknown world or a flag the world does not have.
  nlohmann::json Options(const Flags& flags) const;
  // Options(flags) over `base` (e.g. the world's quick options), the world made of them;
  // a bad value is a UsageError naming its flag.
  std::unique_ptr<worlds::World> Make(const Flags& flags, const nlohmann::json& base = nlohmann::json::object()) const;

 private:
  struct Flag {
    std::string name;
    worlds::OptionKind kind;
    std::vector<std::pair<std::string, std::string>> keys;  // (world, option key) that take it
    int number = 0;
    double value = 0.0;
    std::string text;
  };
  std::string world_;
  std::deque<Flag> flags_;  // stable addresses: Flags binds to their values
};

}  // namespace hpn::cli

#endif  // HPN_TOOL_WORLD_FLAGS_H_
