// hpn/studies/study_world.h: the world most studies run on -- an arm7 corpus, its
// episodes split into train and test by the seed, and the models trained on the train
// side, as `hpn demo` trains them.
//
//   f         residual MLP 256-256 (64-64 quick), 40 epochs
//   habits    one 64-64 network per operator, 40 epochs (30 quick)
//   pooled    one 64-64 network with operator codes and the "any operator" prior
//
// Quick() is the small world the --quick notebooks and the tests use (4 operators,
// 2 tasks, 4 episodes each of 60 steps). Stack() is the stack world instead of arm7
// (`hpn demo --world stack`). Everything is drawn from the seed: the same seed
// gives the same world and the same models.
//
//   StudyWorld w = MakeStudyWorld(StudyWorldOptions::Default(), /*seed=*/0, {.habits = true});
#ifndef HPN_STUDIES_STUDY_WORLD_H_
#define HPN_STUDIES_STUDY_WORLD_H_

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/arm7_world.h"
#include "hpn/models/dynamics_model.h"
#include "hpn/models/habit_model.h"
#include "hpn/models/model_training.h"
#include "hpn/models/stack_world.h"
#include "hpn/split.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

struct StudyWorldOptions {
  std::string world_name = "arm7";  // arm7 (`world`) or stack (`stack`)
  models::Arm7Options world;
  models::StackOptions stack;
  double test_fraction = 0.25;  // of the episodes
  models::DynamicsSpec f_spec{models::DynamicsKind::kResidual, {256, 256}};
  models::DynamicsTraining f_training = DefaultDynamicsTraining();
  models::HabitSpec habit_spec;
  models::HabitTraining habit_training = DefaultHabitTraining(40);

  static StudyWorldOptions Default();
  static StudyWorldOptions Quick();
  // The stack world at its default size, or (quick) 3 operators x 2 tasks x 2 episodes.
  static StudyWorldOptions Stack(bool quick);
  static models::DynamicsTraining DefaultDynamicsTraining();  // 40 epochs
  static models::HabitTraining DefaultHabitTraining(int epochs);
  void Validate() const;
  nlohmann::json ToJson() const;
};

// Which models a study needs.
struct StudyModels {
  bool f = true;
  bool habits = false;
  bool pooled = false;
};

struct StudyWorld {
  uint64_t seed = 0;
  Dataset data;
  DatasetSplit split;
  std::optional<models::DynamicsModel> f;
  std::optional<models::HabitModel> habits;
  std::optional<models::HabitModel> pooled;
  nlohmann::json config;  // what was generated and trained, for the report
};

// Generates the world, splits it and trains the models asked for, all from `seed`.
// Progress: "train f" in epochs, "train habits" / "train pooled habits" in epochs.
StudyWorld MakeStudyWorld(const StudyWorldOptions& options, uint64_t seed, StudyModels models,
                          const StudyContext& context = {});

// f trained on the world's episodes of every operator but `held_out` (the held-out
// operator protocol's f*, docs/method.md §4), with the world's spec and training, from `seed`.
models::DynamicsModel TrainPhysicsWithout(const StudyWorldOptions& options, const Dataset& data, int held_out,
                                          uint64_t seed);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_STUDY_WORLD_H_
