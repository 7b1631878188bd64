#include "hpn/worlds/stack.h"

#include "builtin_worlds.h"
#include "option_values.h"

namespace hpn::worlds {

namespace {

// A function's static: a program's own static initialisers may register worlds first.
const std::string& Name() {
  static const std::string name = models::kStackWorldName;
  return name;
}

models::StackOptions OptionsFromJson(const nlohmann::json& j) {
  using internal::ReadOption;
  models::StackOptions o;
  internal::ReadSizes(j, o);
  if (auto level = internal::ParseOption(j, "command_level", models::ParseCommandLevel)) o.command_level = *level;
  ReadOption(j, "mid_command_grid", o.mid_command_grid);
  ReadOption(j, "mid_command_noise", o.mid_command_noise);
  ReadOption(j, "placement_jitter", o.placement_jitter);
  ReadOption(j, "start_noise", o.start_noise);
  ReadOption(j, "torque_noise", o.physics.torque_noise);
  ReadOption(j, "mjcf", o.mjcf);
  return o;  // Stack's constructor validates
}

// The world's closed loop: the models' phase-machine commander and controllers.
class StackClosedLoop final : public ClosedLoop {
 public:
  explicit StackClosedLoop(models::StackWorld world) : world_(std::move(world)) {}

  int num_operators() const override { return world_.options.num_operators; }
  int num_tasks() const override { return world_.options.num_tasks; }
  Episode RunEpisode(int64_t episode_id, int task_id, const Controller& controller) const override {
    return models::ClosedLoopEpisode(world_, episode_id, task_id, controller);
  }
  Dataset Demonstrations(int count, int64_t first_id) const override {
    return models::GenerateStackEpisodes(world_, count, first_id);
  }
  Controller Scripted(int operator_id, uint64_t seed) const override {
    return models::ScriptedStackController(world_, operator_id, seed);
  }
  Controller Random(uint64_t seed) const override { return models::RandomStackController(world_, seed); }
  std::string PhaseName(int phase) const override { return models::ToString(static_cast<models::StackPhase>(phase)); }

 private:
  models::StackWorld world_;
};

}  // namespace

Stack::Stack(const models::StackOptions& options) : options_(options) { options_.Validate(); }

Stack::Stack(models::StackWorld drawn) : Stack(drawn.options) { drawn_ = std::move(drawn); }

models::StackWorld Stack::Draw(uint64_t seed) const {
  if (drawn_ && drawn_->seed == seed) return *drawn_;
  return models::MakeStackWorld(options_, seed);
}

const std::string& Stack::name() const { return Name(); }

Variables Stack::variables() const {
  const DatasetMetadata m = models::StackMetadata(Draw(drawn_ ? drawn_->seed : 0));
  Variables v = VariablesOf(m);
  // The bounds the past solvers use, as the world_config records them (null: free).
  const nlohmann::json bounds = nlohmann::json::parse(m.world_config_json)["bounds"];
  const auto bound = [](const nlohmann::json& list, size_t i, double& target) {
    if (i < list.size() && list[i].is_number()) target = list[i].get<double>();
  };
  for (size_t i = 0; i < v.state.size(); ++i) {
    bound(bounds["state_lower"], i, v.state[i].lower);
    bound(bounds["state_upper"], i, v.state[i].upper);
    const bool cube = i >= static_cast<size_t>(models::StackPhysics::kCubeA);
    v.state[i].actuation = cube ? Actuation::kContact : Actuation::kDriven;
  }
  for (size_t i = 0; i < v.action.size(); ++i) {
    bound(bounds["action_lower"], i, v.action[i].lower);
    bound(bounds["action_upper"], i, v.action[i].upper);
  }
  return v;
}

WorldSizes Stack::sizes() const {
  return {options_.num_operators, options_.num_tasks, options_.episodes_per_operator_task, options_.steps_per_episode};
}

nlohmann::json Stack::options() const {
  const models::StackOptions& o = options_;
  nlohmann::json j = sizes().ToJson();
  j.update({{"command_level", models::ToString(o.command_level)},
            {"mid_command_grid", o.mid_command_grid},
            {"mid_command_noise", o.mid_command_noise},
            {"placement_jitter", o.placement_jitter},
            {"start_noise", o.start_noise},
            {"torque_noise", o.physics.torque_noise}});
  if (!o.mjcf.empty()) j["mjcf"] = o.mjcf;
  return j;
}

nlohmann::json Stack::ReportJson() const {
  return {{"command_level", models::ToString(options_.command_level)}, {"torque_noise", options_.physics.torque_noise}};
}

Dataset Stack::Generate(uint64_t seed) const { return models::GenerateStack(Draw(seed)); }

std::unique_ptr<models::ObservationModel> Stack::Scene(const models::RenderOptions& options) const {
  return models::ObservationModel::Stack(options, options_.mjcf);
}

std::unique_ptr<ClosedLoop> Stack::ClosedLoopOf(uint64_t seed) const {
  return std::make_unique<StackClosedLoop>(Draw(seed));
}

namespace internal {

WorldType StackWorldType() {
  using K = OptionKind;
  WorldType t;
  t.name = Name();
  t.summary = "a Franka-like arm stacks one cube on another in MuJoCo (contact, closed loop)";
  t.options = SizeOptions();
  t.options.insert(t.options.end(), {
      {"command_level", "command", "command level recorded as u: oracle, mid or coarse", K::kString},
      {"mid_command_grid", "mid-command-grid", "quantisation step of the mid command (m)", K::kDouble},
      {"mid_command_noise", "mid-command-noise", "std added to the mid command after quantising (m)", K::kDouble},
      {"placement_jitter", "placement-jitter", "cube places around the task's nominal ones (m, at most 0.06)",
       K::kDouble},
      {"start_noise", "start-noise", "std of the start posture around home (rad)", K::kDouble},
      {"torque_noise", "torque-noise", "std of the torque noise on each arm joint per substep (N m)", K::kDouble},
      {"mjcf", "mjcf", "the scene as an MJCF file (default: the embedded models/stack/stack.xml)", K::kText},
  });
  const models::StackOptions small = models::StackOptions::Small();
  t.quick_options = {{"num_operators", small.num_operators},
                     {"num_tasks", small.num_tasks},
                     {"episodes_per_operator_task", small.episodes_per_operator_task}};
  t.make = [](const nlohmann::json& options) { return std::make_unique<Stack>(OptionsFromJson(options)); };
  t.of_dataset = [](const DatasetMetadata& metadata) {
    const nlohmann::json config = nlohmann::json::parse(metadata.world_config_json, nullptr, false);
    return std::make_unique<Stack>(models::StackWorldFromJson(config));
  };
  return t;
}

}  // namespace internal

}  // namespace hpn::worlds
