#include "world_flags.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "hpn/internal/check.h"

namespace hpn::cli {

namespace {

// "arm7 8, stack 6": each world's default of the option (`defaults`: each world's
// options() at its defaults), as --help shows it.
std::string Defaults(const std::vector<std::pair<std::string, std::string>>& keys,
                     const std::map<std::string, nlohmann::json>& defaults) {
  std::string text;
  for (const auto& [world, key] : keys) {
    const auto it = defaults.find(world);
    if (it == defaults.end() || !it->second.contains(key)) continue;
    const nlohmann::json& options = it->second;
    const nlohmann::json& v = options[key];
    const std::string value = v.is_string() ? v.get<std::string>()
                              : v.is_number_integer() ? std::to_string(v.get<int64_t>())
                                                      : hpn::internal::FormatValue(v.get<double>());
    text += (text.empty() ? "" : ", ") + (keys.size() == 1 ? value : world + " " + value);
  }
  return text;
}

std::string Worlds(const std::vector<std::pair<std::string, std::string>>& keys) {
  std::string text;
  for (size_t i = 0; i < keys.size(); ++i) text += (i == 0 ? "" : i + 1 == keys.size() ? " or " : ", ") + keys[i].first;
  return text;
}

std::string ReadText(const Flags& flags, const std::string& flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) flags.Fail("--" + flag + " '" + path + "' cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

void WorldFlags::Add(Flags& flags) {
  std::string world_help = "the world:";
  // Each world's help of each flag.
  struct FlagHelp {
    std::string flag, world, text;
  };
  std::vector<FlagHelp> helps;
  std::map<std::string, nlohmann::json> defaults;            // world -> its default options
  for (const std::string& name : worlds::WorldNames()) {
    const worlds::WorldType& type = worlds::FindWorldType(name);
    try {
      defaults[name] = worlds::MakeWorld(name)->options();
    } catch (const std::exception&) {
      // a world that needs options to be made shows no defaults
    }
    world_help += " " + name + ", " + type.summary + ";";
    for (const worlds::WorldOption& option : type.options) {
      Flag* flag = nullptr;
      for (Flag& f : flags_) flag = f.name == option.flag ? &f : flag;
      if (flag == nullptr) flag = &flags_.emplace_back(Flag{option.flag, option.kind, {}});
      flag->keys.emplace_back(name, option.key);
      helps.push_back({option.flag, name, option.help});
    }
  }
  world_help.pop_back();
  flags.Add("world", &world_, world_help);
  for (Flag& flag : flags_) {
    // One help for the worlds that say the same; each world's own where they differ.
    std::vector<std::string> texts;
    for (const FlagHelp& h : helps) {
      if (h.flag == flag.name && std::find(texts.begin(), texts.end(), h.text) == texts.end()) texts.push_back(h.text);
    }
    std::string help;
    if (texts.size() == 1) {
      help = (flag.keys.size() == 1 ? flag.keys[0].first + ": " : "") + texts[0];
    } else {
      for (const FlagHelp& h : helps) {
        if (h.flag == flag.name) help += (help.empty() ? "" : "; ") + h.world + ": " + h.text;
      }
    }
    const std::string shown = flag.kind == worlds::OptionKind::kText ? "" : Defaults(flag.keys, defaults);
    if (!shown.empty()) help += " (default: " + shown + ")";
    const std::string& key = flag.keys.front().second;
    switch (flag.kind) {
      case worlds::OptionKind::kInt: flags.Optional(flag.name, &flag.number, help, key); break;
      case worlds::OptionKind::kDouble: flags.Optional(flag.name, &flag.value, help, key); break;
      case worlds::OptionKind::kString:
      case worlds::OptionKind::kText: flags.Optional(flag.name, &flag.text, help, key); break;
    }
  }
}

nlohmann::json WorldFlags::Options(const Flags& flags) const {
  flags.CheckFlag("world", [&] { worlds::FindWorldType(world_); });
  nlohmann::json options = nlohmann::json::object();
  for (const Flag& flag : flags_) {
    if (!flags.Given(flag.name)) continue;
    const std::string* key = nullptr;
    for (const auto& [world, k] : flag.keys) key = world == world_ ? &k : key;
    if (key == nullptr) flags.Fail("--" + flag.name + " is for --world " + Worlds(flag.keys) + " only");
    switch (flag.kind) {
      case worlds::OptionKind::kInt: options[*key] = flag.number; break;
      case worlds::OptionKind::kDouble: options[*key] = flag.value; break;
      case worlds::OptionKind::kString: options[*key] = flag.text; break;
      case worlds::OptionKind::kText: options[*key] = ReadText(flags, flag.name, flag.text); break;
    }
  }
  return options;
}

std::unique_ptr<worlds::World> WorldFlags::Make(const Flags& flags, const nlohmann::json& base) const {
  nlohmann::json options = base;
  options.update(Options(flags));
  return flags.Check([&] { return worlds::MakeWorld(world_, options); });
}

}  // namespace hpn::cli
