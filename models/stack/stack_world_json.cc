// The stack world's configuration as JSON (DatasetMetadata::world_config_json), both ways.
#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "hpn/internal/check.h"
#include "hpn/models/stack/stack_world.h"

namespace hpn::models {

namespace {

constexpr const char* kFunction = "StackWorldFromJson";

const nlohmann::json& Field(const nlohmann::json& j, const char* name, const std::string& where) {
  if (!j.is_object() || !j.contains(name)) {
    internal::ThrowInvalidArgument(kFunction, where + name, "is missing from the stack world_config.");
  }
  return j.at(name);
}

template <typename T>
T Get(const nlohmann::json& j, const char* name, const std::string& where = "") {
  try {
    return Field(j, name, where).get<T>();
  } catch (const nlohmann::json::exception&) {
    internal::ThrowInvalidArgument(kFunction, where + name, "has the wrong type in the stack world_config.");
  }
}

Eigen::Vector2d GetVector2(const nlohmann::json& j, const char* name, const std::string& where) {
  const auto v = Get<std::vector<double>>(j, name, where);
  if (v.size() != 2) internal::ThrowInvalidArgument(kFunction, where + name, "must have 2 values.");
  return {v[0], v[1]};
}

// The tolerances of StackAims by name, for both directions.
template <typename Aims>
auto Tolerances(Aims& a) {
  using Named = std::pair<const char*, decltype(&a.lift_tolerance_z)>;
  return std::array<Named, 9>{{
      {"approach_tolerance_xy", &a.approach_tolerance_xy}, {"approach_tolerance_z", &a.approach_tolerance_z},
      {"descend_tolerance_xy", &a.descend_tolerance_xy},   {"descend_tolerance_z", &a.descend_tolerance_z},
      {"lift_tolerance_z", &a.lift_tolerance_z},           {"carry_tolerance_xy", &a.carry_tolerance_xy},
      {"carry_tolerance_z", &a.carry_tolerance_z},         {"place_tolerance_xy", &a.place_tolerance_xy},
      {"place_tolerance_z", &a.place_tolerance_z}}};
}

nlohmann::json AimsToJson(const StackAims& a) {
  nlohmann::json j = {{"approach_height", a.approach_height}, {"grasp_offset", a.grasp_offset},
                      {"carry_height", a.carry_height},       {"place_margin", a.place_margin},
                      {"grasp_steps", a.grasp_steps},         {"release_steps", a.release_steps},
                      {"phase_timeout", a.phase_timeout}};
  for (const auto& [name, value] : Tolerances(a)) j[name] = *value;
  return j;
}

StackAims AimsFromJson(const nlohmann::json& j, const std::string& where) {
  StackAims a;
  a.approach_height = Get<double>(j, "approach_height", where);
  a.grasp_offset = Get<double>(j, "grasp_offset", where);
  a.carry_height = Get<double>(j, "carry_height", where);
  a.place_margin = Get<double>(j, "place_margin", where);
  a.grasp_steps = Get<int>(j, "grasp_steps", where);
  a.release_steps = Get<int>(j, "release_steps", where);
  a.phase_timeout = Get<int>(j, "phase_timeout", where);
  for (const auto& [name, value] : Tolerances(a)) *value = Get<double>(j, name, where);
  return a;
}

// Bounds on z and a for the past solvers (null: unbounded): joint and gripper ranges, the
// command ranges; velocities and cube poses are free.
nlohmann::json BoundsToJson(const StackOptions& o) {
  const StackPhysics limits(o.physics, o.mjcf);
  using P = StackPhysics;
  nlohmann::json state_lower(P::kStateDim, nullptr), state_upper(P::kStateDim, nullptr);
  nlohmann::json action_lower = nlohmann::json::array(), action_upper = nlohmann::json::array();
  for (int i = 0; i < P::kJoints; ++i) {
    state_lower[P::kJointPosition + i] = limits.lower()[i];
    state_upper[P::kJointPosition + i] = limits.upper()[i];
    action_lower.push_back(-limits.velocity_limit()[i]);
    action_upper.push_back(limits.velocity_limit()[i]);
  }
  state_lower[P::kOpening] = 0.0;
  state_upper[P::kOpening] = P::kMaxOpening;
  action_lower.push_back(0.0);
  action_upper.push_back(1.0);
  return {{"state_lower", state_lower}, {"state_upper", state_upper}, {"action_lower", action_lower},
          {"action_upper", action_upper}};
}

}  // namespace

nlohmann::json StackWorldToJson(const StackWorld& world) {
  const StackOptions& o = world.options;
  nlohmann::json habits = nlohmann::json::array();
  for (const StackHabit& h : world.habits) {
    nlohmann::json habit = {{"aims", AimsToJson(h.aims)},
                            {"gain", h.gain},
                            {"speed", h.speed},
                            {"posture", h.posture},
                            {"posture_gain", h.posture_gain}};
    h.style.AddToJson(habit);
    habits.push_back(std::move(habit));
  }
  nlohmann::json tasks = nlohmann::json::array();
  for (const StackTask& t : world.tasks) {
    tasks.push_back({{"name", t.name}, {"cube_a", {t.cube_a.x(), t.cube_a.y()}}, {"cube_b", {t.cube_b.x(), t.cube_b.y()}}});
  }
  const StackSuccessTest& s = o.success;
  return {
      {"world", kStackWorldName},
      {"seed", world.seed},
      {"num_operators", o.num_operators},
      {"num_tasks", o.num_tasks},
      {"episodes_per_operator_task", o.episodes_per_operator_task},
      {"steps_per_episode", o.steps_per_episode},
      {"command_level", ToString(o.command_level)},
      {"mid_command_grid", o.mid_command_grid},
      {"mid_command_noise", o.mid_command_noise},
      {"placement_jitter", o.placement_jitter},
      {"start_noise", o.start_noise},
      {"physics", {{"dt", o.physics.dt}, {"torque_noise", o.physics.torque_noise}}},
      {"success",
       {{"horizontal", s.horizontal}, {"vertical", s.vertical}, {"tilt", s.tilt}, {"min_opening", s.min_opening},
        {"max_motion", s.max_motion}, {"hold_steps", s.hold_steps}}},
      {"canonical_aims", AimsToJson(o.canonical_aims)},
      {"bounds", BoundsToJson(o)},
      {"habits", habits},
      {"tasks", tasks},
      {"mujoco_version", mj_versionString()},
      {"mjcf", o.mjcf.empty() ? std::string(EmbeddedStackMjcf()) : o.mjcf},
  };
}

StackWorld StackWorldFromJson(const nlohmann::json& c) {
  if (!c.is_object() || c.value("world", "") != kStackWorldName) {
    internal::ThrowInvalidArgument(kFunction, "world", "is not 'stack': not a stack world_config.");
  }
  StackWorld w;
  StackOptions& o = w.options;
  w.seed = Get<uint64_t>(c, "seed");
  o.num_operators = Get<int>(c, "num_operators");
  o.num_tasks = Get<int>(c, "num_tasks");
  o.episodes_per_operator_task = Get<int>(c, "episodes_per_operator_task");
  o.steps_per_episode = Get<int>(c, "steps_per_episode");
  o.command_level = ParseCommandLevel(Get<std::string>(c, "command_level"));
  o.mid_command_grid = Get<double>(c, "mid_command_grid");
  o.mid_command_noise = Get<double>(c, "mid_command_noise");
  o.placement_jitter = Get<double>(c, "placement_jitter");
  o.start_noise = Get<double>(c, "start_noise");
  const nlohmann::json& physics = Field(c, "physics", "");
  o.physics.dt = Get<double>(physics, "dt", "physics.");
  o.physics.torque_noise = Get<double>(physics, "torque_noise", "physics.");
  const nlohmann::json& success = Field(c, "success", "");
  o.success.horizontal = Get<double>(success, "horizontal", "success.");
  o.success.vertical = Get<double>(success, "vertical", "success.");
  o.success.tilt = Get<double>(success, "tilt", "success.");
  o.success.min_opening = Get<double>(success, "min_opening", "success.");
  o.success.max_motion = Get<double>(success, "max_motion", "success.");
  o.success.hold_steps = Get<int>(success, "hold_steps", "success.");
  o.canonical_aims = AimsFromJson(Field(c, "canonical_aims", ""), "canonical_aims.");
  const std::string mjcf = Get<std::string>(c, "mjcf");
  if (mjcf != EmbeddedStackMjcf()) o.mjcf = mjcf;
  for (const nlohmann::json& h : Field(c, "habits", "")) {
    StackHabit habit;
    habit.aims = AimsFromJson(Field(h, "aims", "habits[]."), "habits[].aims.");
    habit.gain = Get<double>(h, "gain", "habits[].");
    habit.speed = Get<double>(h, "speed", "habits[].");
    const auto posture = Get<std::vector<double>>(h, "posture", "habits[].");
    if (posture.size() != habit.posture.size()) {
      internal::ThrowInvalidArgument(kFunction, "habits[].posture", "must have 7 values, one per joint.");
    }
    std::copy(posture.begin(), posture.end(), habit.posture.begin());
    habit.posture_gain = Get<double>(h, "posture_gain", "habits[].");
    habit.style = OperatorStyle::FromJson(
        h, []<typename T>(const nlohmann::json& j, const char* key) { return Get<T>(j, key, "habits[]."); });
    habit.Validate();
    w.habits.push_back(habit);
  }
  for (const nlohmann::json& t : Field(c, "tasks", "")) {
    StackTask task;
    task.name = Get<std::string>(t, "name", "tasks[].");
    task.cube_a = GetVector2(t, "cube_a", "tasks[].");
    task.cube_b = GetVector2(t, "cube_b", "tasks[].");
    w.tasks.push_back(task);
  }
  if (static_cast<int>(w.habits.size()) != o.num_operators || static_cast<int>(w.tasks.size()) != o.num_tasks) {
    internal::ThrowInvalidArgument(kFunction, "habits", "and tasks must number num_operators and num_tasks.");
  }
  o.Validate();
  return w;
}

}  // namespace hpn::models
