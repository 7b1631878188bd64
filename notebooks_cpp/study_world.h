// The world most notebooks study: arm7 (the default corpus, or a small one with --quick),
// its episodes split 75/25 by the notebook's seed, and a physics f trained on the train
// side as `hpn demo` trains it (fewer epochs and a narrower f with --quick).
#ifndef HPN_NOTEBOOKS_CPP_STUDY_WORLD_H_
#define HPN_NOTEBOOKS_CPP_STUDY_WORLD_H_

#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/adaptation.h"
#include "hpn/models/arm7_world.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"

namespace hpn::notebook {

struct StudyWorld {
  Dataset data;
  DatasetSplit split;
  models::DynamicsModel f;
  nlohmann::json config;  // what was generated and trained, for the report
};

inline models::Arm7Options StudyWorldOptions(bool quick) {
  models::Arm7Options o;
  if (quick) {
    o.num_operators = 4;
    o.num_tasks = 2;
    o.episodes_per_operator_task = 4;
    o.steps_per_episode = 60;
  }
  return o;
}

inline StudyWorld MakeStudyWorld(uint64_t seed, bool quick, bool train_f = true) {
  StudyWorld w;
  const models::Arm7Options options = StudyWorldOptions(quick);
  w.data = models::GenerateArm7(options, seed);
  w.split = Split(w.data, SplitAxis::kEpisode, 0.25, seed);
  const models::DynamicsSpec spec{models::DynamicsKind::kResidual, quick ? std::vector<int>{64, 64} : std::vector<int>{256, 256}};
  models::DynamicsTraining training;
  training.train.epochs = 40;
  training.train.seed = seed;
  if (train_f) w.f = models::FitDynamicsModel(w.split.train, spec, training).model;
  w.config = {{"world", "arm7"},
              {"seed", seed},
              {"operators", options.num_operators},
              {"tasks", options.num_tasks},
              {"transitions", w.data.num_transitions()},
              {"split", "episodes 75/25"},
              {"f", {{"kind", "residual"}, {"hidden", spec.hidden}, {"training", training.ToJson()}}}};
  return w;
}

// Habit models on the study world's train side, as `hpn demo` trains them: per operator
// (pooled = false) or pooled with the "any operator" code.
inline models::HabitModel TrainHabits(const StudyWorld& w, bool pooled, uint64_t seed, bool quick) {
  models::HabitTraining training;
  training.train.epochs = quick ? 30 : 40;
  training.train.seed = seed;
  models::HabitSpec spec;
  spec.pooled = pooled;
  return models::FitHabitModel(w.split.train, spec, training).model;
}

// The held-out-operator protocol's f*: the physics trained on every operator but
// `held_out` (PROTOCOL §4), with the study world's spec.
inline models::DynamicsModel TrainPhysicsWithout(const StudyWorld& w, int held_out, uint64_t seed, bool quick) {
  const models::DynamicsSpec spec{models::DynamicsKind::kResidual, quick ? std::vector<int>{64, 64} : std::vector<int>{256, 256}};
  models::DynamicsTraining training;
  training.train.epochs = 40;
  training.train.seed = seed;
  return models::FitDynamicsModel(Filter(w.data, [held_out](const Episode& e) { return e.operator_id != held_out; }), spec,
                                  training)
      .model;
}

// The held-out-operator protocol once per seed 0, 1, 2 (the shots, the halves, g's weights):
// {"heldout_mse", "clean_physics_mse"} of each run. With ax2 the shots record 2a.
inline std::vector<nlohmann::json> AdaptOverSeeds(const models::DynamicsModel& f_star, const Dataset& data,
                                                  int held_out, int shots, models::AdaptationRegime regime,
                                                  bool ax2 = false) {
  std::vector<nlohmann::json> runs;
  for (uint64_t seed = 0; seed < 3; ++seed) {
    models::AdaptationSets sets = models::MakeAdaptationSets(data, held_out, shots, seed);
    if (ax2) sets.shots.actions *= 2.0;  // the recorded action is twice the one applied
    models::AdaptationOptions options;
    options.regime = regime;
    options.train.seed = seed;
    const models::AdaptationResult r = models::Adapt(f_star, sets.shots, sets.heldout, options);
    runs.push_back({{"heldout_mse", r.heldout_mse}, {"clean_physics_mse", r.clean_physics_mse}});
  }
  return runs;
}

}  // namespace hpn::notebook

#endif  // HPN_NOTEBOOKS_CPP_STUDY_WORLD_H_
