// hpn/models/arm7/arm7_world.h: the arm7 world, hpn's embedded default (docs/method.md §6).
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
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/dataset.h"
#include "hpn/models/arm7/arm7_dynamics.h"
#include "hpn/models/arm7/arm7_operator.h"
#include "hpn/models/arm7/arm7_task.h"

namespace hpn::models {

// The name its datasets record (DatasetMetadata::world) and the world registry knows.
inline constexpr char kArm7WorldName[] = "arm7";

enum class CommandLevel { kOracle, kMid, kCoarse };

HPN_ENUM_NAMES(CommandLevel, ParseCommandLevel, "command level", {CommandLevel::kOracle, "oracle"}, {CommandLevel::kMid, "mid"}, {CommandLevel::kCoarse, "coarse"})

// How hard the world's operators are to tell apart (docs/method.md §6, "Difficulty"):
//   distinct  every habit attribute spans its whole range (spread 1): operators are easy
//             to identify (top1 ~0.9 at K = 8), far easier than real teleoperators
//   subtle    spread kSubtleHabitSpread and kSubtleActionNoiseScale x the action noise,
//             chosen so that operator identification on the default corpus, mean over
//             pipeline seeds, lands in 0.15-0.35 at K = 8 (the paper's DROID regime; one
//             seed's world may fall outside; the sweep is in docs/method.md §6)
enum class HabitPreset { kDistinct, kSubtle };
HPN_ENUM_NAMES(HabitPreset, ParseHabitPreset, "habit preset", {HabitPreset::kDistinct, "distinct"}, {HabitPreset::kSubtle, "subtle"})
inline constexpr double kSubtleHabitSpread = 0.15;
inline constexpr double kSubtleActionNoiseScale = 2.0;
HabitVariety VarietyOf(HabitPreset preset);

// Whole-world presets: default (distinct habits, encoder-level physics noise) and
// droid-like (subtle habits, process and sensor noise chosen so that f's one-step
// shuffle ratio lands near DROID's, about 10-15x, where the default's is ~1000x).
enum class Arm7Preset { kDefault, kDroidLike };
HPN_ENUM_NAMES(Arm7Preset, ParseArm7Preset, "arm7 preset", {Arm7Preset::kDefault, "default"}, {Arm7Preset::kDroidLike, "droid-like"})
inline constexpr double kDroidLikeProcessNoise = 1e-2;  // rad
inline constexpr double kDroidLikeStateNoise = 2e-3;    // rad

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
  double state_noise = 0.0;          // rad, sensor noise on the recorded z (and z'): the physics is unchanged
  HabitVariety habits;               // how far apart operators are (HabitPreset)
  Arm7Dynamics::Parameters physics;

  // The options of a preset (habits, process and state noise), sizes at their defaults.
  static Arm7Options Preset(Arm7Preset preset);
  // "distinct" or "subtle" when the habit knobs are that preset's, else "custom".
  std::string HabitPresetName() const;
  // "default" or "droid-like" when habits and noise are that preset's, else "custom".
  std::string PresetName() const;

  int num_episodes() const {
    return num_operators * num_tasks * episodes_per_operator_task;
  }
  // Throws std::invalid_argument / std::domain_error naming the bad option.
  void Validate() const;
};

// A preset's difficulty with each knob given overriding it: what `hpn generate --preset
// P --habit-preset H --habit-spread S ...` means, in that order.
struct Arm7Difficulty {
  Arm7Preset preset = Arm7Preset::kDefault;
  std::optional<HabitPreset> habit_preset;
  std::optional<double> habit_spread, action_noise_scale, process_noise, state_noise;

  // Sets o's habits, process noise and state noise, keeping its sizes; then validates o.
  void ApplyTo(Arm7Options& o) const;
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

// What a dataset of the world records of it: names and units, operators, tasks, and
// world_config_json (Arm7WorldToJson).
DatasetMetadata Arm7Metadata(const Arm7World& world);

// The world's options, habits and tasks, as stored in DatasetMetadata::world_config_json.
nlohmann::json Arm7WorldToJson(const Arm7World& world);

// The same transitions with the command u recomputed at another lossiness level, from
// the tasks stored in the dataset's world_config (mid noise drawn from `seed`). Throws
// std::invalid_argument if the dataset is not an arm7 dataset.
Dataset WithCommandLevel(const Dataset& data, CommandLevel level, uint64_t seed);

}  // namespace hpn::models

#endif  // HPN_MODELS_ARM7_WORLD_H_
