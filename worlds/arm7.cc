#include "hpn/worlds/arm7.h"

#include "builtin_worlds.h"
#include "option_values.h"

namespace hpn::worlds {

namespace {

// A function's static: a program's own static initialisers may register worlds first.
const std::string& Name() {
  static const std::string name = models::kArm7WorldName;
  return name;
}

models::Arm7Options OptionsFromJson(const nlohmann::json& j) {
  using internal::OptionalOption;
  using internal::ParseOption;
  using internal::ReadOption;
  models::Arm7Options o;
  internal::ReadSizes(j, o);
  ReadOption(j, "waypoints_per_task", o.waypoints_per_task);
  if (auto level = ParseOption(j, "command_level", models::ParseCommandLevel)) o.command_level = *level;
  ReadOption(j, "mid_command_grid", o.mid_command_grid);
  ReadOption(j, "mid_command_noise", o.mid_command_noise);
  ReadOption(j, "start_noise", o.start_noise);
  // The difficulty in its order: the preset, the habit preset over it, each knob over both.
  models::Arm7Difficulty d;
  if (auto preset = ParseOption(j, "preset", models::ParseArm7Preset)) d.preset = *preset;
  d.habit_preset = ParseOption(j, "habit_preset", models::ParseHabitPreset);
  d.habit_spread = OptionalOption<double>(j, "habit_spread");
  d.action_noise_scale = OptionalOption<double>(j, "action_noise_scale");
  d.process_noise = OptionalOption<double>(j, "process_noise");
  d.state_noise = OptionalOption<double>(j, "state_noise");
  d.ApplyTo(o);
  return o;
}

}  // namespace

Arm7::Arm7(const models::Arm7Options& options) : options_(options) { options_.Validate(); }

const std::string& Arm7::name() const { return Name(); }

Variables Arm7::variables() const {
  Variables v = VariablesOf(models::Arm7Metadata(models::MakeArm7World(options_, 0)));
  const models::Arm7Dynamics::Parameters& p = options_.physics;
  for (size_t i = 0; i < v.state.size(); ++i) {
    v.state[i].lower = p.lower[i];
    v.state[i].upper = p.upper[i];
    v.action[i].lower = -p.velocity_limit[i];
    v.action[i].upper = p.velocity_limit[i];
  }
  return v;
}

WorldSizes Arm7::sizes() const {
  return {options_.num_operators, options_.num_tasks, options_.episodes_per_operator_task, options_.steps_per_episode};
}

nlohmann::json Arm7::options() const {
  const models::Arm7Options& o = options_;
  nlohmann::json j = sizes().ToJson();
  j.update({{"waypoints_per_task", o.waypoints_per_task},
            {"command_level", models::ToString(o.command_level)},
            {"mid_command_grid", o.mid_command_grid},
            {"mid_command_noise", o.mid_command_noise},
            {"start_noise", o.start_noise},
            {"habit_spread", o.habits.spread},
            {"action_noise_scale", o.habits.action_noise_scale},
            {"process_noise", o.physics.process_noise},
            {"state_noise", o.state_noise}});
  // The knobs alone make the world again; the preset names say what they amount to.
  if (o.PresetName() != "custom") j["preset"] = o.PresetName();
  if (o.HabitPresetName() != "custom") j["habit_preset"] = o.HabitPresetName();
  return j;
}

nlohmann::json Arm7::ReportJson() const {
  const models::Arm7Options& o = options_;
  return {{"difficulty",
           {{"preset", o.PresetName()},
            {"habit_preset", o.HabitPresetName()},
            {"habit_spread", o.habits.spread},
            {"action_noise_scale", o.habits.action_noise_scale},
            {"process_noise", o.physics.process_noise},
            {"state_noise", o.state_noise}}}};
}

Dataset Arm7::Generate(uint64_t seed) const { return models::GenerateArm7(options_, seed); }

std::unique_ptr<models::ObservationModel> Arm7::Scene(const models::RenderOptions& options) const {
  return models::ObservationModel::Arm7(options);
}

namespace internal {

WorldType Arm7WorldType() {
  using K = OptionKind;
  WorldType t;
  t.name = Name();
  t.summary = "a 7-DoF joint-space arm, operators with distinct habits (the embedded default)";
  t.options = SizeOptions();
  t.options.insert(t.options.end(), {
      {"waypoints_per_task", "waypoints", "waypoints per task", K::kInt},
      {"command_level", "command", "command level recorded as u: oracle, mid or coarse", K::kString},
      {"mid_command_grid", "mid-command-grid", "quantisation step of the mid command (rad)", K::kDouble},
      {"mid_command_noise", "mid-command-noise", "std added to the mid command after quantising (rad)", K::kDouble},
      {"start_noise", "start-noise", "std of the start posture around the task's (rad)", K::kDouble},
      {"preset", "preset",
       "default, or droid-like (subtle habits, process and sensor noise: a shuffle ratio near real data's ~10-15x)",
       K::kString},
      {"habit_preset", "habit-preset",
       "distinct (every habit attribute over its whole range; the default's) or subtle (operators drawn close "
       "together, identification near real teleoperators')",
       K::kString},
      {"habit_spread", "habit-spread",
       "fraction of each habit attribute's range the operators share, in [0, 1] (distinct 1, subtle " +
           hpn::internal::FormatValue(models::kSubtleHabitSpread) + ")",
       K::kDouble},
      {"action_noise_scale", "action-noise-scale",
       "multiplies every operator's action noise (distinct 1, subtle " +
           hpn::internal::FormatValue(models::kSubtleActionNoiseScale) + ")",
       K::kDouble},
      {"process_noise", "process-noise", "std of the noise on z' per step (rad)", K::kDouble},
      {"state_noise", "state-noise", "sensor noise on the recorded z and z' (rad)", K::kDouble},
  });
  t.quick_options = {{"num_operators", 4}, {"num_tasks", 2}, {"episodes_per_operator_task", 4}, {"steps_per_episode", 60}};
  t.make = [](const nlohmann::json& options) { return std::make_unique<Arm7>(OptionsFromJson(options)); };
  // The world_config holds the options at its top level (process_noise under physics); the
  // preset names it records are derived from the knobs ("custom" among them), not read.
  std::vector<std::string> keys;
  for (const WorldOption& o : t.options) {
    if (o.key != "preset" && o.key != "habit_preset" && o.key != "process_noise") keys.push_back(o.key);
  }
  t.of_dataset = [keys](const DatasetMetadata& metadata) {
    const nlohmann::json config = nlohmann::json::parse(metadata.world_config_json, nullptr, false);
    nlohmann::json options = PickOptions(config, keys);
    if (config.is_object() && config.contains("physics")) {
      options.update(PickOptions(config["physics"], {"process_noise"}));
    }
    return MakeWorld(Name(), options);
  };
  return t;
}

}  // namespace internal

}  // namespace hpn::worlds
