// hpn/models/stack/stack_world.h: the stack world, a contact-rich kernel in MuJoCo
// (docs/method.md §6).
//
// A Franka-like arm with a parallel gripper stacks cube A on cube B (StackPhysics), K
// scripted operators with distinct habits (StackOperator), tasks that are layouts of the
// two cubes (StackTask), and a command u (4 values) at one of three lossiness levels:
//
//   oracle   u = the canonical sub-goal of the current phase: grip target (m), open flag
//   mid      u = that target quantised to a grid, plus noise; the flag as it is
//   coarse   u = the task's nominal (x, y) of A and of B, a function of the task alone
//
// Every episode records whether it succeeded (StackSuccessTest on its last states).
// Everything is drawn from the seed: habits and tasks from one stream, each episode from
// a stream of its own, so the same seed gives the same dataset, bit for bit (for one
// build of MuJoCo; episodes run in parallel, each on its own simulation).
//
//   hpn::models::StackOptions options;              // 6 operators, 4 tasks, 38,400 transitions
//   hpn::Dataset d = hpn::models::GenerateStack(options, /*seed=*/0);
#ifndef HPN_MODELS_STACK_WORLD_H_
#define HPN_MODELS_STACK_WORLD_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/arm7/arm7_world.h"  // CommandLevel
#include "hpn/models/stack/stack_operator.h"
#include "hpn/models/stack/stack_physics.h"
#include "hpn/models/stack/stack_task.h"

namespace hpn::models {

// The name its datasets record (DatasetMetadata::world) and the world registry knows.
inline constexpr char kStackWorldName[] = "stack";

struct StackOptions {
  int num_operators = 6;
  int num_tasks = 4;
  int episodes_per_operator_task = 8;
  int steps_per_episode = 200;        // 10 s at 20 Hz
  CommandLevel command_level = CommandLevel::kOracle;
  double mid_command_grid = 0.02;     // m, quantisation step of the mid command
  double mid_command_noise = 0.005;   // m, std added after quantising
  double placement_jitter = 0.03;     // m, cube places around the task's nominal ones
  double start_noise = 0.05;          // rad, std of the start posture around home
  StackPhysics::Parameters physics;
  StackSuccessTest success;
  // The aims of the canonical phase machine: the recorded command u follows it, and it is
  // the closed-loop commander.
  StackAims canonical_aims;
  std::string mjcf;                   // MJCF text of the scene; empty = the embedded one

  // The small world of tests and --quick runs: 3 operators x 2 tasks x 2 episodes.
  static StackOptions Small();
  int num_episodes() const { return num_operators * num_tasks * episodes_per_operator_task; }
  // Throws std::invalid_argument / std::domain_error naming the bad option.
  void Validate() const;
};

struct StackWorld {
  StackOptions options;
  uint64_t seed = 0;
  std::vector<StackHabit> habits;  // size num_operators
  std::vector<StackTask> tasks;    // size num_tasks
};

// Draws the habits and tasks for `seed`.
StackWorld MakeStackWorld(const StackOptions& options, uint64_t seed);

// Rolls out every episode of the world (in parallel; the result does not depend on it).
Dataset GenerateStack(const StackWorld& world);
Dataset GenerateStack(const StackOptions& options, uint64_t seed);

// `count` further episodes of the world, for adaptation or evaluation: episode ids
// first_id, first_id + 1, ..., operator i % K and task (i / K) % T, each drawn from the
// stream of its id (the corpus's episodes use the same rule for their own ids, with the
// task varying fastest, so take ids past the corpus's: they give fresh episodes).
Dataset GenerateStackEpisodes(const StackWorld& world, int count, int64_t first_id);

// What a dataset of the world records of it: names and units, operators, tasks, and
// world_config_json (StackWorldToJson).
DatasetMetadata StackMetadata(const StackWorld& world);

// The world's options, habits, tasks and MJCF text, as stored in world_config_json.
nlohmann::json StackWorldToJson(const StackWorld& world);
// The world a stack dataset's world_config describes. Throws std::invalid_argument
// naming the missing or bad field.
StackWorld StackWorldFromJson(const nlohmann::json& config);

// The start of an episode of `task_id`: placement and start posture drawn from `rng`
// (the episode's own stream), the simulation set to it.
Eigen::VectorXd StartEpisode(const StackWorld& world, int task_id, StackPhysics& sim, std::mt19937_64& rng);

// The command u at the world's level for a canonical sub-goal.
Eigen::VectorXd StackCommand(const StackOptions& options, const StackTask& task, const StackSubgoal& subgoal,
                             std::mt19937_64& rng);

// A closed-loop controller: the action for state z and command u.
using StackController = std::function<Eigen::VectorXd(const Eigen::VectorXd& z, const Eigen::VectorXd& u)>;

// One closed-loop episode: the world's commander (the phase machine with canonical aims)
// gives u from the state, `controller` the action. The episode's states, actions, next
// states, commands, phases and success are recorded as a dataset episode would be.
Episode ClosedLoopEpisode(const StackWorld& world, int64_t episode_id, int task_id, const StackController& controller);

// The scripted operator `operator_id` as a closed-loop controller, the privileged
// ceiling: it runs its own phase machine on the state and ignores u. A controller keeps
// memory (phase, previous action): make one per episode. Noise is drawn from `seed`.
StackController ScriptedStackController(const StackWorld& world, int operator_id, uint64_t seed);

// Joint velocities uniform within their limits and a random gripper command: the floor.
StackController RandomStackController(const StackWorld& world, uint64_t seed);

}  // namespace hpn::models

#endif  // HPN_MODELS_STACK_WORLD_H_
