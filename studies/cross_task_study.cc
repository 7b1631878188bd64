#include "hpn/studies/cross_task_study.h"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <set>
#include <string>

#include "hpn/inference/feasible_set.h"
#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/split.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

models::DynamicsTraining CrossTaskOptions::DefaultDynamicsTraining() {
  models::DynamicsTraining t;
  t.train.epochs = 20;
  return t;
}

inference::ReverseScoringOptions CrossTaskOptions::DefaultScoring() {
  inference::ReverseScoringOptions s;
  s.num_trials = 500;
  return s;
}

void CrossTaskOptions::Validate() const {
  f_training.train.Validate();
  habit_training.train.Validate();
  scoring.Validate();
  if (habit_spec.pooled) {
    hpn::internal::ThrowInvalidArgument("CrossTaskOptions", "habit_spec", "must be per operator, not pooled.");
  }
}

nlohmann::json CrossTaskOptions::ToJson() const {
  nlohmann::json f = f_training.ToJson(), g = habit_training.ToJson(), s = scoring.ToJson();
  f.erase("seed");
  g.erase("seed");
  s.erase("seed");
  return {{"f", {{"kind", models::ToString(f_spec.kind)}, {"hidden", f_spec.hidden}, {"training", f}}},
          {"habits", {{"hidden", habit_spec.hidden}, {"activation", models::ToString(habit_spec.activation)},
                      {"training", g}}},
          {"scoring", s},
          {"tasks", tasks},
          {"test_set", "half of every operator's episodes of the held-out task, seeded"},
          {"feasible_probability", inference::FeasibleSet(1).probability()}};
}

namespace {

constexpr const char* kFunction = "CrossTask";

// The episodes of one held-out task j, by id: T_j, half (rounded down, at least one) of
// every operator's task-j episodes by a seeded shuffle, and `dropped`, as many of each
// operator's other-task episodes as its other half of task j holds, so that the models
// trained with the task see as many episodes of each operator as those trained without
// it: the ratios then compare seeing the task with not seeing it, not more data with less.
struct HeldOut {
  std::set<int64_t> test, dropped;
};
HeldOut HeldOutEpisodes(const Dataset& data, int task, uint64_t seed) {
  const int k_total = data.metadata.num_operators();
  std::vector<std::vector<int64_t>> ids(k_total), elsewhere(k_total);
  for (const Episode& e : data.episodes) (e.task_id == task ? ids : elsewhere)[e.operator_id].push_back(e.episode_id);
  HeldOut out;
  for (int k = 0; k < k_total; ++k) {
    const std::string who = "operator " + std::to_string(k) + " (" + data.metadata.operator_names[k] + ")";
    if (ids[k].size() < 2) {
      hpn::internal::ThrowInvalidArgument(kFunction, who + " has " + std::to_string(ids[k].size()) +
                                                         " episodes of task " + std::to_string(task) +
                                                         ", but a held-out task needs at least 2 of every operator.");
    }
    const size_t test = ids[k].size() / 2, seen = ids[k].size() - test;
    if (elsewhere[k].size() <= seen) {
      hpn::internal::ThrowInvalidArgument(kFunction, who + " has " + std::to_string(elsewhere[k].size()) +
                                                         " episodes outside task " + std::to_string(task) +
                                                         ", but needs more than " + std::to_string(seen) +
                                                         " (its training half of the task) to match the data sizes.");
    }
    std::mt19937_64 rng(DeriveSeed(DeriveSeed(seed, 1 + static_cast<uint64_t>(task)), k));
    Shuffle(ids[k], rng);
    Shuffle(elsewhere[k], rng);
    out.test.insert(ids[k].begin(), ids[k].begin() + static_cast<std::ptrdiff_t>(test));
    out.dropped.insert(elsewhere[k].begin(), elsewhere[k].begin() + static_cast<std::ptrdiff_t>(seen));
  }
  return out;
}

// The true operator's habit on the held-out transitions: mean log-density per action and
// the action MSE, over every operator's transitions.
struct HabitFit {
  double log_likelihood = 0.0, mse = 0.0;
};
HabitFit ReadHabits(inference::HabitsView g, const Dataset& test) {
  HabitFit fit;
  fit.log_likelihood = inference::OwnOperatorLogLikelihood(g, test);
  int64_t n = 0;
  for (int k = 0; k < test.metadata.num_operators(); ++k) {
    const TransitionTable t =
        Filter(test, [k](const Episode& e) { return e.operator_id == k; }).Flatten();
    if (t.size() == 0) continue;
    fit.mse += (g.PredictBatch(k, t.states, t.commands) - t.actions).colwise().squaredNorm().sum();
    n += t.size();
  }
  fit.mse /= static_cast<double>(n);
  return fit;
}

double GtFeasible(const models::DynamicsModel& f, const TransitionTable& t) {
  return inference::PhysicsCalibration(f, t, inference::FeasibleSet(f.state_dim()));
}

}  // namespace

CrossTaskRun CrossTask(const Dataset& data, const CrossTaskOptions& options, const StudyContext& context) {
  options.Validate();
  const int num_tasks = data.metadata.num_tasks();
  if (num_tasks < 2) hpn::internal::ThrowInvalidArgument(kFunction, "needs at least two tasks.");
  if (data.metadata.num_operators() < 2) {
    hpn::internal::ThrowInvalidArgument(kFunction, "needs at least two operators (the win rate compares them).");
  }
  std::vector<int> tasks = options.tasks;
  if (tasks.empty()) {
    for (int j = 0; j < num_tasks; ++j) tasks.push_back(j);
  }
  for (size_t i = 0; i < tasks.size(); ++i) {
    const int j = tasks[i];
    if (j < 0 || j >= num_tasks) {
      hpn::internal::ThrowInvalidArgument(kFunction, "task " + std::to_string(j) + " is not in the dataset (" +
                                                         std::to_string(num_tasks) + " tasks).");
    }
    if (std::count(tasks.begin(), tasks.begin() + static_cast<std::ptrdiff_t>(i), j) > 0) {
      hpn::internal::ThrowInvalidArgument(kFunction, "task " + std::to_string(j) + " is named twice.");
    }
  }
  CrossTaskRun run;
  int done = 0;
  for (int j : tasks) {
    const HeldOut held_out = HeldOutEpisodes(data, j, options.seed);
    const Dataset test = Filter(data, [&](const Episode& e) { return held_out.test.count(e.episode_id) > 0; });
    const Dataset with = Filter(data, [&](const Episode& e) {
      return held_out.test.count(e.episode_id) == 0 && held_out.dropped.count(e.episode_id) == 0;
    });
    const Dataset without = Filter(data, [j](const Episode& e) { return e.task_id != j; });
    const TransitionTable t = test.Flatten();

    const auto train_f = [&](const Dataset& d, uint64_t stream) {
      models::DynamicsTraining training = options.f_training;
      training.train.seed = DeriveSeed(options.seed, stream);
      return models::FitDynamicsModel(d, options.f_spec, training).model;
    };
    const auto train_g = [&](const Dataset& d, uint64_t stream) {
      models::HabitTraining training = options.habit_training;
      training.train.seed = DeriveSeed(options.seed, stream);
      return models::FitHabitModel(d, options.habit_spec, training).model;
    };
    // With and without share their training seeds: they differ only in the data.
    const uint64_t stream = 100 + 10 * static_cast<uint64_t>(j);
    const models::DynamicsModel f_with = train_f(with, stream), f_without = train_f(without, stream);
    const models::HabitModel g_with = train_g(with, stream + 1), g_without = train_g(without, stream + 1);

    inference::ReverseScoringOptions scoring = options.scoring;
    scoring.seed = DeriveSeed(options.seed, stream + 2);
    const inference::ReverseScoringResult in_task = ScoreReverse(f_with, g_with, std::nullopt, test, scoring);
    const inference::ReverseScoringResult out_of_task = ScoreReverse(f_with, g_without, std::nullopt, test, scoring);

    const double mse_with = f_with.MeanSquaredError(t.states, t.actions, t.next_states);
    const double mse_without = f_without.MeanSquaredError(t.states, t.actions, t.next_states);
    const HabitFit h_with = ReadHabits(g_with, test), h_without = ReadHabits(g_without, test);
    CrossTaskRecord record;
    record.task = j;
    record.task_name = data.metadata.task_names[j];
    record.test_episodes = static_cast<int64_t>(test.episodes.size());
    record.train_episodes = static_cast<int64_t>(with.episodes.size());
    record.physics_mse_ratio = mse_without / mse_with;
    record.gt_feasible_held_out = GtFeasible(f_without, t);
    record.gt_feasible_in_task = GtFeasible(f_with, t);
    record.habit_mse_ratio = h_without.mse / h_with.mse;
    record.habit_log_likelihood_ratio = h_with.log_likelihood - h_without.log_likelihood;
    record.win_rate_held_out = out_of_task.win_rate;
    record.win_rate_in_task = in_task.win_rate;
    record.physics_mse = {mse_with, mse_without};
    record.habit_mse = {h_with.mse, h_without.mse};
    record.habit_log_likelihood = {h_with.log_likelihood, h_without.log_likelihood};
    record.mass_lift = {in_task.mass_lift, out_of_task.mass_lift};
    run.tasks.push_back(std::move(record));
    context.Progress("cross_task", ++done, static_cast<int64_t>(tasks.size()));
  }
  // The means over tasks, figure by figure.
  const double n = static_cast<double>(run.tasks.size());
  std::apply(
      [&](const auto&... field) {
        for (const CrossTaskRecord& r : run.tasks) ((run.*field.member += r.*field.member), ...);
        ((run.*field.member /= n), ...);
      },
      CrossTaskFigures::Fields());
  return run;
}

namespace {

// data_of(seed) is the corpus a seed reads; the reference lives until the next call.
SeededRuns<CrossTaskRun> OverSeeds(const std::function<const Dataset&(uint64_t)>& data_of, CrossTaskOptions options,
                                   const std::vector<uint64_t>& seeds, SeedScope scope, const StudyContext& context) {
  CheckSeeds(seeds);
  int64_t finished = 0;
  SeededRuns<CrossTaskRun> out = RepeatOverSeeds<CrossTaskRun>(seeds, scope, context.ranks, [&](uint64_t seed) {
    options.seed = seed;
    const Dataset& data = data_of(seed);
    const int64_t tasks = options.tasks.empty() ? data.metadata.num_tasks() : static_cast<int64_t>(options.tasks.size());
    const int64_t total = tasks * static_cast<int64_t>(seeds.size());
    StudyContext inner{context.command, [&](std::string_view, int64_t done, int64_t) {
                         context.Progress("cross_task", finished + done, total);
                       }};
    CrossTaskRun run = CrossTask(data, options, inner);
    finished += tasks;
    return run;
  });
  StampReport(out.report, "cross_task", context.command, options.ToJson());
  return out;
}

}  // namespace

SeededRuns<CrossTaskRun> CrossTaskOverSeeds(const Dataset& data, CrossTaskOptions options,
                                            const std::vector<uint64_t>& seeds, const StudyContext& context) {
  return OverSeeds([&](uint64_t) -> const Dataset& { return data; }, std::move(options), seeds, SeedScope::kTraining,
                   context);
}

SeededRuns<CrossTaskRun> CrossTaskOverWorlds(const StudyWorldOptions& world, CrossTaskOptions options,
                                             const std::vector<uint64_t>& seeds, const StudyContext& context) {
  Dataset current;  // the seed's world, drawn when its run starts
  SeededRuns<CrossTaskRun> out = OverSeeds(
      [&](uint64_t seed) -> const Dataset& { return current = MakeStudyWorld(world, seed, {.f = false}).data; },
      std::move(options), seeds, SeedScope::kPipeline, context);
  // Task j of one world has nothing to do with task j of another: per task, only per seed.
  out.report.erase("tasks");
  out.report["std"].erase("tasks");
  out.report["config"]["world"] = world.ToJson();
  return out;
}

}  // namespace hpn::studies
