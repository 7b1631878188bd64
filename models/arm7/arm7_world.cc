#include "hpn/models/arm7/arm7_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

void Arm7Options::Validate() const {
  constexpr const char* kFunction = "Arm7Options::Validate";
  internal::CheckPositive(kFunction, "num_operators", num_operators);
  internal::CheckPositive(kFunction, "num_tasks", num_tasks);
  internal::CheckPositive(kFunction, "episodes_per_operator_task", episodes_per_operator_task);
  internal::CheckPositive(kFunction, "steps_per_episode", steps_per_episode);
  internal::CheckPositive(kFunction, "waypoints_per_task", waypoints_per_task);
  if (waypoints_per_task > steps_per_episode) {
    internal::ThrowInvalidArgument(kFunction, "waypoints_per_task",
                                   "is " + std::to_string(waypoints_per_task) + ", but must not exceed steps_per_episode (" +
                                       std::to_string(steps_per_episode) + ").");
  }
  internal::CheckPositive(kFunction, "mid_command_grid", mid_command_grid);
  internal::CheckNonNegative(kFunction, "mid_command_noise", mid_command_noise);
  internal::CheckNonNegative(kFunction, "start_noise", start_noise);
  internal::CheckNonNegative(kFunction, "state_noise", state_noise);
  habits.Validate();
  physics.Validate();
}

HabitVariety VarietyOf(HabitPreset preset) {
  if (preset == HabitPreset::kSubtle) return {kSubtleHabitSpread, kSubtleActionNoiseScale};
  return {};
}

Arm7Options Arm7Options::Preset(Arm7Preset preset) {
  Arm7Options o;
  if (preset == Arm7Preset::kDroidLike) {
    o.habits = VarietyOf(HabitPreset::kSubtle);
    o.physics.process_noise = kDroidLikeProcessNoise;
    o.state_noise = kDroidLikeStateNoise;
  }
  return o;
}

void Arm7Difficulty::ApplyTo(Arm7Options& o) const {
  const Arm7Options p = Arm7Options::Preset(preset);
  o.habits = habit_preset ? VarietyOf(*habit_preset) : p.habits;
  o.habits.spread = habit_spread.value_or(o.habits.spread);
  o.habits.action_noise_scale = action_noise_scale.value_or(o.habits.action_noise_scale);
  o.physics.process_noise = process_noise.value_or(p.physics.process_noise);
  o.state_noise = state_noise.value_or(p.state_noise);
  o.Validate();
}

namespace {

bool SameHabits(const HabitVariety& a, const HabitVariety& b) {
  return a.spread == b.spread && a.action_noise_scale == b.action_noise_scale;
}

}  // namespace

std::string Arm7Options::HabitPresetName() const {
  for (const auto& [preset, name] : kHabitPresetNames.entries) {
    if (SameHabits(habits, VarietyOf(preset))) return name;
  }
  return "custom";
}

std::string Arm7Options::PresetName() const {
  for (const auto& [preset, name] : kArm7PresetNames.entries) {
    const Arm7Options o = Preset(preset);
    if (SameHabits(habits, o.habits) && physics.process_noise == o.physics.process_noise &&
        state_noise == o.state_noise) {
      return name;
    }
  }
  return "custom";
}

Arm7World MakeArm7World(const Arm7Options& options, uint64_t seed) {
  options.Validate();
  Arm7World world;
  world.options = options;
  world.seed = seed;
  std::mt19937_64 rng(DeriveSeed(seed, 0));
  world.habits = SampleOperatorHabits(options.num_operators, options.physics, options.habits, rng);
  for (int i = 0; i < options.num_tasks; ++i) {
    world.tasks.push_back(SampleArm7Task("task" + std::to_string(i),
                                         options.waypoints_per_task, options.physics, rng));
  }
  return world;
}

namespace {

// The recorded command for the current waypoint at a lossiness level.
Eigen::VectorXd Command(CommandLevel level, const Arm7Options& options, const Arm7Task& task,
                        const Eigen::VectorXd& goal, std::mt19937_64& rng) {
  switch (level) {
    case CommandLevel::kOracle:
      return goal;
    case CommandLevel::kMid: {
      Eigen::VectorXd u(goal.size());
      for (int i = 0; i < goal.size(); ++i) {
        u[i] = options.mid_command_grid * std::round(goal[i] / options.mid_command_grid) +
               options.mid_command_noise * StandardNormal(rng);
      }
      return u;
    }
    case CommandLevel::kCoarse:
      return task.Centroid();
  }
  return goal;
}

// The sensor's draws have a stream of their own, so a noiseless world's bytes do not
// depend on whether the option exists.
constexpr uint64_t kSensorSeedStream = 0x73656e736f72ull;  // "sensor"

// Sensor noise on an episode's recorded states: each true state gets one draw, so the
// recorded z' of step t is still the recorded z of step t + 1.
void AddStateNoise(const Arm7World& world, Episode& e) {
  const double sigma = world.options.state_noise;
  if (sigma == 0.0) return;
  std::mt19937_64 rng(DeriveSeed(DeriveSeed(world.seed, kSensorSeedStream), e.episode_id));
  Eigen::MatrixXd noise(e.states.rows(), e.states.cols() + 1);
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = sigma * StandardNormal(rng);
  e.states += noise.leftCols(e.states.cols());
  e.next_states += noise.rightCols(e.states.cols());
}

Episode RollOut(const Arm7World& world, const Arm7Dynamics& dynamics, int64_t episode_id,
                int operator_id, int task_id) {
  const Arm7Options& o = world.options;
  const Arm7Task& task = world.tasks[task_id];
  std::mt19937_64 rng(DeriveSeed(world.seed, 1 + episode_id));
  Arm7Operator op(world.habits[operator_id], o.physics);
  const Eigen::MatrixXd task_map = Arm7TaskMap();

  const int steps = o.steps_per_episode;
  const int segment = (steps + o.waypoints_per_task - 1) / o.waypoints_per_task;
  Episode e;
  e.episode_id = episode_id;
  e.operator_id = operator_id;
  e.task_id = task_id;
  e.states.resize(Arm7Dynamics::kStateDim, steps);
  e.actions.resize(Arm7Dynamics::kActionDim, steps);
  e.next_states.resize(Arm7Dynamics::kStateDim, steps);
  e.commands.resize(kArm7TaskDim, steps);
  e.steps.resize(steps);
  e.phases.resize(steps);

  Eigen::VectorXd z = task.start_posture;
  for (int i = 0; i < z.size(); ++i) {
    z[i] = std::clamp(z[i] + o.start_noise * StandardNormal(rng), o.physics.lower[i],
                      o.physics.upper[i]);
  }
  const Eigen::VectorXd start = task_map * z;
  for (int t = 0; t < steps; ++t) {
    const int phase = std::min(t / segment, o.waypoints_per_task - 1);
    const Eigen::VectorXd& goal = task.waypoints[phase];
    const Eigen::VectorXd& segment_start = phase == 0 ? start : task.waypoints[phase - 1];
    const double progress = std::min(1.0, static_cast<double>(t - phase * segment) / segment);
    const Eigen::VectorXd u = Command(o.command_level, o, task, goal, rng);
    const Eigen::VectorXd a = op.Act(z, goal, segment_start, progress, t * o.physics.dt, rng);
    const Eigen::VectorXd next = dynamics.Step(z, a, rng);
    e.states.col(t) = z;
    e.actions.col(t) = a;
    e.next_states.col(t) = next;
    e.commands.col(t) = u;
    e.steps[t] = t;
    e.phases[t] = phase;
    z = next;
  }
  AddStateNoise(world, e);
  return e;
}

}  // namespace

DatasetMetadata Arm7Metadata(const Arm7World& world) {
  DatasetMetadata m;
  m.world = kArm7WorldName;
  m.seed = world.seed;
  m.dt = world.options.physics.dt;
  m.command_level = ToString(world.options.command_level);
  for (int i = 0; i < Arm7Dynamics::kStateDim; ++i) {
    m.state.names.push_back("joint" + std::to_string(i));
    m.state.units.push_back("rad");
    m.action.names.push_back("joint" + std::to_string(i) + "_velocity");
    m.action.units.push_back("rad/s");
  }
  for (int i = 0; i < kArm7TaskDim; ++i) {
    m.command.names.push_back("goal" + std::to_string(i));
    m.command.units.push_back("rad");
  }
  for (int k = 0; k < world.options.num_operators; ++k) {
    m.operator_names.push_back("op" + std::to_string(k));
  }
  for (const Arm7Task& task : world.tasks) m.task_names.push_back(task.name);
  m.world_config_json = Arm7WorldToJson(world).dump();
  return m;
}

Dataset GenerateArm7(const Arm7World& world) {
  const Arm7Options& o = world.options;
  o.Validate();
  const Arm7Dynamics dynamics(o.physics);
  Dataset d;
  d.metadata = Arm7Metadata(world);
  d.episodes.reserve(o.num_episodes());
  int64_t episode_id = 0;
  for (int r = 0; r < o.episodes_per_operator_task; ++r) {
    for (int k = 0; k < o.num_operators; ++k) {
      for (int task = 0; task < o.num_tasks; ++task) {
        d.episodes.push_back(RollOut(world, dynamics, episode_id++, k, task));
      }
    }
  }
  return d;
}

Dataset GenerateArm7(const Arm7Options& options, uint64_t seed) {
  return GenerateArm7(MakeArm7World(options, seed));
}

nlohmann::json Arm7WorldToJson(const Arm7World& world) {
  const Arm7Options& o = world.options;
  const Arm7Dynamics::Parameters& p = o.physics;
  nlohmann::json habits = nlohmann::json::array();
  for (const OperatorHabit& h : world.habits) {
    nlohmann::json habit = {{"gain", h.gain},
                            {"speed_fraction", h.speed_fraction},
                            {"bias", h.bias},
                            {"posture", h.posture},
                            {"posture_gain", h.posture_gain},
                            {"overshoot", h.overshoot}};
    h.style.AddToJson(habit);
    habits.push_back(std::move(habit));
  }
  nlohmann::json tasks = nlohmann::json::array();
  for (const Arm7Task& t : world.tasks) {
    nlohmann::json waypoints = nlohmann::json::array();
    for (const Eigen::VectorXd& w : t.waypoints) {
      waypoints.push_back(std::vector<double>(w.data(), w.data() + w.size()));
    }
    tasks.push_back({{"name", t.name},
                     {"start_posture", std::vector<double>(t.start_posture.data(),
                                                           t.start_posture.data() +
                                                               t.start_posture.size())},
                     {"waypoints", waypoints}});
  }
  return {
      {"world", kArm7WorldName},
      {"seed", world.seed},
      {"num_operators", o.num_operators},
      {"num_tasks", o.num_tasks},
      {"episodes_per_operator_task", o.episodes_per_operator_task},
      {"steps_per_episode", o.steps_per_episode},
      {"waypoints_per_task", o.waypoints_per_task},
      {"command_level", ToString(o.command_level)},
      {"mid_command_grid", o.mid_command_grid},
      {"mid_command_noise", o.mid_command_noise},
      {"start_noise", o.start_noise},
      {"state_noise", o.state_noise},
      {"preset", o.PresetName()},
      {"habit_preset", o.HabitPresetName()},
      {"habit_spread", o.habits.spread},
      {"action_noise_scale", o.habits.action_noise_scale},
      {"physics",
       {{"dt", p.dt},
        {"lower", p.lower},
        {"upper", p.upper},
        {"velocity_limit", p.velocity_limit},
        {"coupling", p.coupling},
        {"sag", p.sag},
        {"process_noise", p.process_noise}}},
      {"habits", habits},
      {"tasks", tasks},
  };
}

Dataset WithCommandLevel(const Dataset& data, CommandLevel level, uint64_t seed) {
  constexpr const char* kFunction = "WithCommandLevel";
  if (data.metadata.world != kArm7WorldName) {
    internal::ThrowInvalidArgument(kFunction, "the dataset's world is '" + data.metadata.world +
                                                  "', but commands can be recomputed only for arm7.");
  }
  const nlohmann::json config = nlohmann::json::parse(data.metadata.world_config_json, nullptr, false);
  if (config.is_discarded() || !config.contains("tasks")) {
    internal::ThrowInvalidArgument(kFunction, "the dataset's world_config has no tasks.");
  }
  Arm7Options options;
  options.mid_command_grid = config.value("mid_command_grid", options.mid_command_grid);
  options.mid_command_noise = config.value("mid_command_noise", options.mid_command_noise);
  std::vector<Arm7Task> tasks;
  for (const auto& t : config["tasks"]) {
    Arm7Task task;
    task.name = t.value("name", "");
    for (const auto& w : t["waypoints"]) {
      const auto values = w.get<std::vector<double>>();
      task.waypoints.push_back(Eigen::Map<const Eigen::VectorXd>(values.data(), values.size()));
    }
    tasks.push_back(std::move(task));
  }
  Dataset out = data;
  out.metadata.command_level = ToString(level);
  for (Episode& e : out.episodes) {
    if (e.task_id < 0 || e.task_id >= static_cast<int>(tasks.size())) {
      internal::ThrowInvalidArgument(kFunction, "episode " + std::to_string(e.episode_id) +
                                                    " has a task the world_config lacks.");
    }
    const Arm7Task& task = tasks[e.task_id];
    std::mt19937_64 rng(DeriveSeed(seed, 1 + e.episode_id));
    for (int64_t t = 0; t < e.num_transitions(); ++t) {
      const int phase = std::clamp<int>(e.phases[t], 0, static_cast<int>(task.waypoints.size()) - 1);
      e.commands.col(t) = Command(level, options, task, task.waypoints[phase], rng);
    }
  }
  return out;
}

}  // namespace hpn::models
