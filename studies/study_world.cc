#include "hpn/studies/study_world.h"

#include "hpn/internal/check.h"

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

StudyWorldOptions StudyWorldOptions::Default() { return {}; }

StudyWorldOptions StudyWorldOptions::Quick() {
  StudyWorldOptions o;
  o.world.num_operators = 4;
  o.world.num_tasks = 2;
  o.world.episodes_per_operator_task = 4;
  o.world.steps_per_episode = 60;
  o.f_spec.hidden = {64, 64};
  o.habit_training = DefaultHabitTraining(30);
  return o;
}

StudyWorldOptions StudyWorldOptions::Stack(bool quick) {
  StudyWorldOptions o = quick ? Quick() : Default();
  o.world_name = "stack";
  if (quick) o.stack = models::StackOptions::Small();
  return o;
}

void StudyWorldOptions::Validate() const {
  if (world_name != "arm7" && world_name != "stack") {
    hpn::internal::ThrowInvalidArgument("StudyWorldOptions", "world_name",
                                        "is '" + world_name + "', but must be arm7 or stack.");
  }
  if (world_name == "stack") stack.Validate();
  world.Validate();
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

}  // namespace

nlohmann::json StudyWorldOptions::ToJson() const {
  const bool arm7 = world_name == "arm7";
  return {{"world", world_name},
          {"operators", arm7 ? world.num_operators : stack.num_operators},
          {"tasks", arm7 ? world.num_tasks : stack.num_tasks},
          {"episodes_per_operator_task", arm7 ? world.episodes_per_operator_task : stack.episodes_per_operator_task},
          {"steps_per_episode", arm7 ? world.steps_per_episode : stack.steps_per_episode},
          {"difficulty", arm7 ? nlohmann::json{{"preset", world.PresetName()},
                                               {"habit_preset", world.HabitPresetName()},
                                               {"habit_spread", world.habits.spread},
                                               {"action_noise_scale", world.habits.action_noise_scale},
                                               {"process_noise", world.physics.process_noise},
                                               {"state_noise", world.state_noise}}
                              : nlohmann::json()},
          {"split", {{"axis", "episode"}, {"test_fraction", test_fraction}}},
          {"f", {{"kind", models::ToString(f_spec.kind)}, {"hidden", f_spec.hidden},
                 {"activation", models::ToString(f_spec.activation)}, {"training", TrainingJson(f_training)}}},
          {"habits", {{"hidden", habit_spec.hidden}, {"activation", models::ToString(habit_spec.activation)},
                      {"training", TrainingJson(habit_training)}}}};
}

StudyWorld MakeStudyWorld(const StudyWorldOptions& options, uint64_t seed, StudyModels which,
                          const StudyContext& context) {
  options.Validate();
  StudyWorld w;
  w.seed = seed;
  w.data = options.world_name == "stack" ? models::GenerateStack(options.stack, seed)
                                          : models::GenerateArm7(options.world, seed);
  w.split = Split(w.data, SplitAxis::kEpisode, options.test_fraction, seed);
  w.config = options.ToJson();
  w.config["seed"] = seed;
  w.config["transitions"] = w.data.num_transitions();
  auto epochs = [&](const char* task) {
    return [&context, task](const models::TrainProgress& p) { context.Progress(task, p.epoch, p.num_epochs); };
  };
  if (which.f) {
    models::DynamicsTraining training = options.f_training;
    training.train.seed = seed;
    training.train.progress = epochs("train f");
    w.f = models::FitDynamicsModel(w.split.train, options.f_spec, training).model;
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
  const Dataset others = Filter(data, [held_out](const Episode& e) { return e.operator_id != held_out; });
  return models::FitDynamicsModel(others, options.f_spec, training).model;
}

}  // namespace hpn::studies
