// hpn/models/arm7_world.h: the arm7 world, hpn's embedded default (docs/method.md §6).
//
// A 7-DoF joint-space arm (Arm7Dynamics), K operators with distinct habits
// (OperatorHabit), several tasks of waypoints (Arm7Task), and a command u at one of
// three lossiness levels:
//
//   oracle   u = the current waypoint (task space, exact)
//   mid      u = the waypoint quantised to a grid, plus noise
//   coarse   u = the task's centroid, a function of the task id alone
//
// Everything is drawn from the seed: the habits and tasks from one stream, each
// episode from a stream of its own (hpn::DeriveSeed), so the same seed gives the same
// dataset, bit for bit. Episodes are laid out for every (repetition, operator, task).
//
//   hpn::models::Arm7Options options;          // defaults: 8 operators, 30,720 transitions
//   hpn::Dataset d = hpn::models::GenerateArm7(options, /*seed=*/0);
#ifndef HPN_MODELS_ARM7_WORLD_H_
#define HPN_MODELS_ARM7_WORLD_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/dataset.h"
#include "hpn/models/arm7_dynamics.h"
#include "hpn/models/arm7_operator.h"
#include "hpn/models/arm7_task.h"

namespace hpn::models {

enum class CommandLevel { kOracle, kMid, kCoarse };

HPN_ENUM_NAMES(CommandLevel, ParseCommandLevel, "command level", {CommandLevel::kOracle, "oracle"}, {CommandLevel::kMid, "mid"}, {CommandLevel::kCoarse, "coarse"})

struct Arm7Options {
  int num_operators = 8;
  int num_tasks = 4;
  int episodes_per_operator_task = 8;
  int steps_per_episode = 120;
  int waypoints_per_task = 4;
  CommandLevel command_level = CommandLevel::kOracle;
  double mid_command_grid = 0.25;    // rad, quantisation step of the mid command
  double mid_command_noise = 0.05;   // rad, std added after quantising
  double start_noise = 0.05;         // rad, std of the start posture around the task's
  Arm7Dynamics::Parameters physics;

  int num_episodes() const {
    return num_operators * num_tasks * episodes_per_operator_task;
  }
  // Throws std::invalid_argument / std::domain_error naming the bad option.
  void Validate() const;
};

struct Arm7World {
  Arm7Options options;
  uint64_t seed = 0;
  std::vector<OperatorHabit> habits;  // size num_operators
  std::vector<Arm7Task> tasks;        // size num_tasks
};

// Draws the habits and tasks for `seed`.
Arm7World MakeArm7World(const Arm7Options& options, uint64_t seed);

// Rolls out every episode of the world.
Dataset GenerateArm7(const Arm7World& world);
Dataset GenerateArm7(const Arm7Options& options, uint64_t seed);

// The world's options, habits and tasks, as stored in DatasetMetadata::world_config_json.
nlohmann::json Arm7WorldToJson(const Arm7World& world);

// The same transitions with the command u recomputed at another lossiness level, from
// the tasks stored in the dataset's world_config (mid noise drawn from `seed`). Throws
// std::invalid_argument if the dataset is not an arm7 dataset.
Dataset WithCommandLevel(const Dataset& data, CommandLevel level, uint64_t seed);

}  // namespace hpn::models

#endif  // HPN_MODELS_ARM7_WORLD_H_
