// hpn/studies/study_world.h: the one recipe every study's world follows -- a registered
// world's corpus (hpn/worlds/world_registry.h), its episodes split into train and test
// by the seed, and the models trained on the train side, as `hpn demo` trains them.
//
//   f         residual MLP 256-256 (64-64 quick), 40 epochs
//   habits    one 64-64 network per operator, 40 epochs (30 quick)
//   pooled    one 64-64 network with operator codes and the "any operator" prior
//
// Quick(world) is the small world the --quick notebooks and the tests use: the world's
// quick sizes (WorldType::quick_options; arm7: 4 operators, 2 tasks, 4 episodes each of
// 60 steps). Everything is drawn from the seed: the same seed gives the same world and
// the same models.
//
//   StudyWorld w = MakeStudyWorld(StudyWorldOptions::Default("stack"), /*seed=*/0, {.habits = true});
#ifndef HPN_STUDIES_STUDY_WORLD_H_
#define HPN_STUDIES_STUDY_WORLD_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "hpn/studies/study_context.h"
#include "hpn/worlds/world.h"

namespace hpn::studies {

struct StudyWorldOptions {
  std::string world = "arm7";                                // a registered world's name
  nlohmann::json world_options = nlohmann::json::object();  // its options over its defaults
  double test_fraction = 0.25;                               // of the episodes
  models::DynamicsSpec f_spec{models::DynamicsKind::kResidual, {256, 256}};
  models::DynamicsTraining f_training = DefaultDynamicsTraining();
  models::HabitSpec habit_spec;
  models::HabitTraining habit_training = DefaultHabitTraining(40);

  static StudyWorldOptions Default(std::string world = "arm7");
  // The world at its quick sizes, f 64-64, habits 30 epochs.
  static StudyWorldOptions Quick(std::string world = "arm7");
  static models::DynamicsTraining DefaultDynamicsTraining();  // 40 epochs
  static models::HabitTraining DefaultHabitTraining(int epochs);
  // The world these options name. Throws what MakeWorld throws.
  std::unique_ptr<worlds::World> MakeWorld() const;
  void Validate() const;
  // The world's name, sizes and report fields (World::ReportJson), the split, f and g.
  nlohmann::json ToJson() const;
};

// Which models a study needs.
struct StudyModels {
  bool f = true;
  bool habits = false;
  bool pooled = false;
  // Set: f is trained without this operator's episodes (-1: with every operator's), and
  // the config records it as held_out_operator.
  std::optional<int> f_without_operator;
};

struct StudyWorld {
  uint64_t seed = 0;
  std::shared_ptr<const worlds::World> world;
  Dataset data;
  DatasetSplit split;
  std::optional<models::DynamicsModel> f;
  std::optional<models::HabitModel> habits;
  std::optional<models::HabitModel> pooled;
  nlohmann::json config;  // what was generated and trained, for the report
};

// Generates the world, splits it and trains the models asked for, all from `seed`.
// Progress: "generate", "train f" in epochs, "train habits" / "train pooled habits" in epochs.
StudyWorld MakeStudyWorld(const StudyWorldOptions& options, uint64_t seed, StudyModels models,
                          const StudyContext& context = {});

// f trained on the world's episodes of every operator but `held_out` (the held-out
// operator protocol's f*, docs/method.md §4), with the world's spec and training, from `seed`.
models::DynamicsModel TrainPhysicsWithout(const StudyWorldOptions& options, const Dataset& data, int held_out,
                                          uint64_t seed);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_STUDY_WORLD_H_
