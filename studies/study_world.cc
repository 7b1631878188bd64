#include "hpn/studies/study_world.h"

#include "hpn/internal/check.h"
#include "hpn/worlds/world_registry.h"

namespace hpn::studies {

models::DynamicsTraining StudyWorldOptions::DefaultDynamicsTraining() {
  models::DynamicsTraining t;
  t.train.epochs = 40;
  return t;
}

models::HabitTraining StudyWorldOptions::DefaultHabitTraining(int epochs) {
  models::HabitTraining t;
  t.train.epochs = epochs;
  return t;
}

StudyWorldOptions StudyWorldOptions::Default(std::string world) {
  StudyWorldOptions o;
  o.world = std::move(world);
  return o;
}

StudyWorldOptions StudyWorldOptions::Quick(std::string world) {
  StudyWorldOptions o = Default(std::move(world));
  o.world_options = worlds::FindWorldType(o.world).quick_options;
  o.f_spec.hidden = {64, 64};
  o.habit_training = DefaultHabitTraining(30);
  return o;
}

std::unique_ptr<worlds::World> StudyWorldOptions::MakeWorld() const { return worlds::MakeWorld(world, world_options); }

void StudyWorldOptions::Validate() const {
  MakeWorld();
  hpn::internal::CheckInRange("StudyWorldOptions", "test_fraction", test_fraction, 0.0, 0.9);
  f_training.train.Validate();
  habit_training.train.Validate();
}

namespace {

// A training configuration without its seed: every draw of a study world (the data, the
// split and each model's training) takes the world's seed, written beside it.
template <typename Training>
nlohmann::json TrainingJson(const Training& training) {
  nlohmann::json j = training.ToJson();
  j.erase("seed");
  return j;
}

Dataset WithoutOperator(const Dataset& data, int held_out) {
  return Filter(data, [held_out](const Episode& e) { return e.operator_id != held_out; });
}

}  // namespace

nlohmann::json StudyWorldOptions::ToJson() const {
  const std::unique_ptr<worlds::World> w = MakeWorld();
  const worlds::WorldSizes sizes = w->sizes();
  nlohmann::json j = {
      {"world", w->name()},
      {"operators", sizes.num_operators},
      {"tasks", sizes.num_tasks},
      {"episodes_per_operator_task", sizes.episodes_per_operator_task},
      {"steps_per_episode", sizes.steps_per_episode},
      {"split", {{"axis", "episode"}, {"test_fraction", test_fraction}}},
      {"f", {{"kind", models::ToString(f_spec.kind)}, {"hidden", f_spec.hidden},
             {"activation", models::ToString(f_spec.activation)}, {"training", TrainingJson(f_training)}}},
      {"habits", {{"hidden", habit_spec.hidden}, {"activation", models::ToString(habit_spec.activation)},
                  {"training", TrainingJson(habit_training)}}}};
  j.update(w->ReportJson());
  return j;
}

StudyWorld MakeStudyWorld(const StudyWorldOptions& options, uint64_t seed, StudyModels which,
                          const StudyContext& context) {
  options.Validate();
  StudyWorld w;
  w.seed = seed;
  w.world = options.MakeWorld();
  context.Progress("generate", 0, 1);
  w.data = w.world->Generate(seed);
  context.Progress("generate", 1, 1);
  w.split = Split(w.data, SplitAxis::kEpisode, options.test_fraction, seed);
  w.config = options.ToJson();
  w.config["seed"] = seed;
  w.config["transitions"] = w.data.num_transitions();
  if (which.f_without_operator) w.config["held_out_operator"] = *which.f_without_operator;
  auto epochs = [&](const char* task) {
    return [&context, task](const models::TrainProgress& p) { context.Progress(task, p.epoch, p.num_epochs); };
  };
  if (which.f) {
    models::DynamicsTraining training = options.f_training;
    training.train.seed = seed;
    training.train.progress = epochs("train f");
    const int held_out = which.f_without_operator.value_or(-1);
    w.f = held_out < 0 ? models::FitDynamicsModel(w.split.train, options.f_spec, training).model
                       : models::FitDynamicsModel(WithoutOperator(w.split.train, held_out), options.f_spec, training).model;
  }
  for (const bool pooled : {false, true}) {
    if (pooled ? !which.pooled : !which.habits) continue;
    models::HabitTraining training = options.habit_training;
    training.train.seed = seed;
    training.train.progress = epochs(pooled ? "train pooled habits" : "train habits");
    models::HabitSpec spec = options.habit_spec;
    spec.pooled = pooled;
    (pooled ? w.pooled : w.habits) = models::FitHabitModel(w.split.train, spec, training).model;
  }
  return w;
}

models::DynamicsModel TrainPhysicsWithout(const StudyWorldOptions& options, const Dataset& data, int held_out,
                                          uint64_t seed) {
  models::DynamicsTraining training = options.f_training;
  training.train.seed = seed;
  return models::FitDynamicsModel(WithoutOperator(data, held_out), options.f_spec, training).model;
}

}  // namespace hpn::studies
