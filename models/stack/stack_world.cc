#include "hpn/models/stack/stack_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

using P = StackPhysics;

// A stream per episode, disjoint from the world's own (stream 0).
uint64_t EpisodeStream(int64_t episode_id) { return 1 + static_cast<uint64_t>(episode_id); }

Eigen::Vector4d YawQuaternion(double yaw) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return {q.w(), q.x(), q.y(), q.z()};
}

// Appends column t of an episode being recorded.
void Record(Episode& e, int64_t t, const Eigen::VectorXd& z, const Eigen::VectorXd& a, const Eigen::VectorXd& next,
            const Eigen::VectorXd& u, StackPhase phase) {
  e.states.col(t) = z;
  e.actions.col(t) = a;
  e.next_states.col(t) = next;
  e.commands.col(t) = u;
  e.steps[t] = t;
  e.phases[t] = static_cast<int>(phase);
}

Episode EmptyEpisode(const StackOptions& o, int64_t episode_id, int operator_id, int task_id) {
  Episode e;
  e.episode_id = episode_id;
  e.operator_id = operator_id;
  e.task_id = task_id;
  const int t = o.steps_per_episode;
  e.states.resize(P::kStateDim, t);
  e.actions.resize(P::kActionDim, t);
  e.next_states.resize(P::kStateDim, t);
  e.commands.resize(4, t);
  e.steps.resize(t);
  e.phases.resize(t);
  return e;
}

Episode RollOut(const StackWorld& world, const StackPhysics& prototype, int64_t episode_id, int operator_id,
                int task_id) {
  const StackOptions& o = world.options;
  std::mt19937_64 rng(DeriveSeed(world.seed, EpisodeStream(episode_id)));
  StackPhysics sim(prototype);
  Eigen::VectorXd z = StartEpisode(world, task_id, sim, rng);
  StackOperator op(world.habits[operator_id]);
  const StackAims& canonical = o.canonical_aims;
  Episode e = EmptyEpisode(o, episode_id, operator_id, task_id);
  for (int t = 0; t < o.steps_per_episode; ++t) {
    const Eigen::VectorXd a = op.Act(sim, z, t * o.physics.dt, rng);
    const StackSubgoal told = SubgoalOf(op.phase(), z, sim.GripPosition(), canonical);
    const Eigen::VectorXd u = StackCommand(o, world.tasks[task_id], told, rng);
    sim.Step(a, &rng);
    const Eigen::VectorXd next = sim.State();
    Record(e, t, z, a, next, u, op.phase());
    z = next;
  }
  e.success = o.success.Succeeded(e.next_states);
  return e;
}

}  // namespace

DatasetMetadata StackMetadata(const StackWorld& world) {
  const StackOptions& o = world.options;
  DatasetMetadata m;
  m.world = kStackWorldName;
  m.seed = world.seed;
  m.dt = o.physics.dt;
  m.command_level = ToString(o.command_level);
  auto add = [](NamedDimensions& d, const std::string& name, const char* unit) {
    d.names.push_back(name);
    d.units.push_back(unit);
  };
  for (int i = 0; i < P::kJoints; ++i) add(m.state, "joint" + std::to_string(i), "rad");
  for (int i = 0; i < P::kJoints; ++i) add(m.state, "joint" + std::to_string(i) + "_velocity", "rad/s");
  add(m.state, "gripper_opening", "m");
  for (const char* cube : {"cube_a", "cube_b"}) {
    for (const char* axis : {"x", "y", "z"}) add(m.state, std::string(cube) + "_" + axis, "m");
    for (const char* part : {"qw", "qx", "qy", "qz"}) add(m.state, std::string(cube) + "_" + part, "1");
  }
  for (int i = 0; i < P::kJoints; ++i) add(m.action, "joint" + std::to_string(i) + "_velocity", "rad/s");
  add(m.action, "gripper_command", "1");
  if (o.command_level == CommandLevel::kCoarse) {
    for (const char* name : {"task_cube_a_x", "task_cube_a_y", "task_cube_b_x", "task_cube_b_y"}) add(m.command, name, "m");
  } else {
    for (const char* name : {"target_x", "target_y", "target_z"}) add(m.command, name, "m");
    add(m.command, "gripper_open", "1");
  }
  for (int k = 0; k < o.num_operators; ++k) m.operator_names.push_back("op" + std::to_string(k));
  for (const StackTask& t : world.tasks) m.task_names.push_back(t.name);
  m.world_config_json = StackWorldToJson(world).dump();
  return m;
}

StackOptions StackOptions::Small() {
  StackOptions o;
  o.num_operators = 3;
  o.num_tasks = 2;
  o.episodes_per_operator_task = 2;
  return o;
}

void StackOptions::Validate() const {
  constexpr const char* kFunction = "StackOptions";
  internal::CheckPositive(kFunction, "num_operators", num_operators);
  internal::CheckPositive(kFunction, "num_tasks", num_tasks);
  internal::CheckPositive(kFunction, "episodes_per_operator_task", episodes_per_operator_task);
  internal::CheckPositive(kFunction, "steps_per_episode", steps_per_episode);
  internal::CheckPositive(kFunction, "mid_command_grid", mid_command_grid);
  internal::CheckNonNegative(kFunction, "mid_command_noise", mid_command_noise);
  internal::CheckInRange(kFunction, "placement_jitter", placement_jitter, 0.0, 0.06);
  internal::CheckNonNegative(kFunction, "start_noise", start_noise);
  physics.Validate();
  success.Validate();
  canonical_aims.Validate();
  if (success.hold_steps > steps_per_episode) {
    internal::ThrowInvalidArgument(kFunction, "success.hold_steps",
                                   "is " + std::to_string(success.hold_steps) +
                                       ", but must not exceed steps_per_episode (" + std::to_string(steps_per_episode) + ").");
  }
}

StackWorld MakeStackWorld(const StackOptions& options, uint64_t seed) {
  options.Validate();
  StackWorld world;
  world.options = options;
  world.seed = seed;
  std::mt19937_64 rng(DeriveSeed(seed, 0));
  world.habits = SampleStackHabits(options.num_operators, rng);
  world.tasks = SampleStackTasks(options.num_tasks, rng);
  return world;
}

Eigen::VectorXd StartEpisode(const StackWorld& world, int task_id, StackPhysics& sim,
                             std::mt19937_64& rng) {
  const StackOptions& o = world.options;
  const StackPlacement place = SamplePlacement(world.tasks.at(task_id), o.placement_jitter, rng);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(P::kStateDim);
  for (int i = 0; i < P::kJoints; ++i) {
    z[P::kJointPosition + i] =
        std::clamp(kStackHomePosture[i] + o.start_noise * StandardNormal(rng), sim.lower()[i], sim.upper()[i]);
  }
  z[P::kOpening] = P::kMaxOpening;
  z.segment<3>(P::kCubeA) << place.cube_a.x(), place.cube_a.y(), P::kCubeHalfSize;
  z.segment<4>(P::kCubeA + 3) = YawQuaternion(place.yaw_a);
  z.segment<3>(P::kCubeB) << place.cube_b.x(), place.cube_b.y(), P::kCubeHalfSize;
  z.segment<4>(P::kCubeB + 3) = YawQuaternion(place.yaw_b);
  sim.SetState(z);
  return sim.State();
}

Eigen::VectorXd StackCommand(const StackOptions& o, const StackTask& task, const StackSubgoal& subgoal,
                             std::mt19937_64& rng) {
  Eigen::VectorXd u = CommandOf(subgoal);
  switch (o.command_level) {
    case CommandLevel::kOracle: break;
    case CommandLevel::kMid:
      for (int i = 0; i < 3; ++i) {
        u[i] = o.mid_command_grid * std::round(u[i] / o.mid_command_grid) + o.mid_command_noise * StandardNormal(rng);
      }
      break;
    case CommandLevel::kCoarse: u << task.cube_a, task.cube_b; break;
  }
  return u;
}

Dataset GenerateStackEpisodes(const StackWorld& world, int count, int64_t first_id) {
  const StackOptions& o = world.options;
  o.Validate();
  internal::CheckNonNegative("GenerateStackEpisodes", "count", count);
  const StackPhysics prototype(o.physics, o.mjcf);
  Dataset d;
  d.metadata = StackMetadata(world);
  d.episodes.resize(count);
  tbb::parallel_for(0, count, [&](int i) {
    const int op = i % o.num_operators, task = (i / o.num_operators) % o.num_tasks;
    d.episodes[i] = RollOut(world, prototype, first_id + i, op, task);
  });
  return d;
}

Dataset GenerateStack(const StackWorld& world) {
  const StackOptions& o = world.options;
  o.Validate();
  const StackPhysics prototype(o.physics, o.mjcf);
  Dataset d;
  d.metadata = StackMetadata(world);
  d.episodes.resize(o.num_episodes());
  // Episode ids are laid out for every (repetition, operator, task), as arm7's.
  tbb::parallel_for(0, o.num_episodes(), [&](int id) {
    const int task = id % o.num_tasks, op = (id / o.num_tasks) % o.num_operators;
    d.episodes[id] = RollOut(world, prototype, id, op, task);
  });
  return d;
}

Dataset GenerateStack(const StackOptions& options, uint64_t seed) { return GenerateStack(MakeStackWorld(options, seed)); }

Episode ClosedLoopEpisode(const StackWorld& world, int64_t episode_id, int task_id, const StackController& controller) {
  const StackOptions& o = world.options;
  std::mt19937_64 rng(DeriveSeed(world.seed, EpisodeStream(episode_id)));
  StackPhysics sim(o.physics, o.mjcf);
  Eigen::VectorXd z = StartEpisode(world, task_id, sim, rng);
  StackPhaseMachine commander(o.canonical_aims);
  Episode e = EmptyEpisode(o, episode_id, -1, task_id);
  for (int t = 0; t < o.steps_per_episode; ++t) {
    const StackSubgoal goal = commander.Update(z, sim.GripPosition());
    const Eigen::VectorXd u = StackCommand(o, world.tasks[task_id], goal, rng);
    Eigen::VectorXd a = controller(z, u);
    if (a.size() != P::kActionDim || !a.allFinite()) {
      internal::ThrowDomainError("ClosedLoopEpisode", "controller",
                                 "returned " + std::to_string(a.size()) + " values" +
                                     (a.allFinite() ? "" : " with NaN or Inf") + " at step " + std::to_string(t) +
                                     ", but the stack action has 8 finite values.");
    }
    sim.Step(a, &rng);
    const Eigen::VectorXd next = sim.State();
    Record(e, t, z, a, next, u, goal.phase);
    z = next;
  }
  e.success = o.success.Succeeded(e.next_states);
  return e;
}

StackController ScriptedStackController(const StackWorld& world, int operator_id, uint64_t seed) {
  struct State {
    StackPhysics kinematics;
    StackOperator op;
    std::mt19937_64 rng;
    int step = 0;
  };
  auto state = std::make_shared<State>(State{StackPhysics(world.options.physics, world.options.mjcf),
                                             StackOperator(world.habits.at(operator_id)), std::mt19937_64(seed)});
  const double dt = world.options.physics.dt;
  return [state, dt](const Eigen::VectorXd& z, const Eigen::VectorXd& /*u*/) {
    state->kinematics.SetState(z);
    return state->op.Act(state->kinematics, z, dt * state->step++, state->rng);
  };
}

StackController RandomStackController(const StackWorld& world, uint64_t seed) {
  auto rng = std::make_shared<std::mt19937_64>(seed);
  const StackPhysics limits(world.options.physics, world.options.mjcf);
  const StackPhysics::Joints vmax = limits.velocity_limit();
  return [rng, vmax](const Eigen::VectorXd& /*z*/, const Eigen::VectorXd& /*u*/) {
    Eigen::VectorXd a(P::kActionDim);
    for (int i = 0; i < P::kJoints; ++i) a[i] = Uniform(*rng, -vmax[i], vmax[i]);
    a[P::kJoints] = Uniform01(*rng);
    return a;
  };
}

}  // namespace hpn::models
