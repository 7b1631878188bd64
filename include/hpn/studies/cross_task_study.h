// hpn/studies/cross_task_study.h: what a held-out task costs the habit and the physics
// (docs/method.md §3, "Cross-task transfer").
//
// For each held-out task j, half of every operator's task-j episodes (seeded) are the
// test set T_j. Four models are trained with the same specs, options and seeds:
//
//   f_with     on every episode but T_j (all tasks, task j's other half among them), less
//              as many other-task episodes per operator as that half holds (seeded), so
//              that it sees as many episodes of each operator as f_without
//   f_without  on the episodes of the other tasks
//   g_with     per operator, on f_with's episodes
//   g_without  per operator, on f_without's episodes
//
// and read on T_j:
//
//   physics  MSE ratio f_without / f_with, and gt_feasible of each: the share of T_j's
//            true transitions inside its own 99% feasible set F (the calibration guard's
//            figure: 0.99 expected where f's noise model fits)
//   habits   action MSE ratio g_without / g_with, the log-likelihood ratio per action
//            mean log N_with - mean log N_without (nats) of the true operator's habit, and
//            the reverse-scoring win rate (correct vs wrong operator prior) on T_j with
//            f_with (trained with the task) and each g: the habit, not the physics, is
//            what is held out
//
// The paper finds cross-task habit transfer inconclusive (win rate about 57%, ratio near
// 1: "weak"); a ratio near 1 and a win rate that holds mean the habit transfers.
//
//   CrossTaskOptions options;                   // every task, f 64-64 20 epochs, g 64-64 30
//   SeededRuns<CrossTaskRun> r = CrossTaskOverSeeds(data, options, {0, 1, 2});
#ifndef HPN_STUDIES_CROSS_TASK_STUDY_H_
#define HPN_STUDIES_CROSS_TASK_STUDY_H_

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/internal/json_fields.h"
#include "hpn/models/model_training.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

struct CrossTaskOptions {
  models::DynamicsSpec f_spec{models::DynamicsKind::kResidual, {64, 64}};
  models::DynamicsTraining f_training = DefaultDynamicsTraining();
  models::HabitSpec habit_spec;
  models::HabitTraining habit_training = StudyWorldOptions::DefaultHabitTraining(30);
  inference::ReverseScoringOptions scoring = DefaultScoring();
  std::vector<int> tasks;  // held out in turn; empty: every task
  uint64_t seed = 0;       // T_j's halves, every model's training and the trials

  static models::DynamicsTraining DefaultDynamicsTraining();  // 20 epochs
  static inference::ReverseScoringOptions DefaultScoring();   // 500 trials, M = 32
  void Validate() const;
  nlohmann::json ToJson() const;  // without the seed
};

// The readouts of one held-out task, and their means over the tasks of a run.
struct CrossTaskFigures {
  double physics_mse_ratio = 0.0;           // f_without / f_with
  double gt_feasible_held_out = 0.0;        // f_without's
  double gt_feasible_in_task = 0.0;         // f_with's
  double habit_mse_ratio = 0.0;             // g_without / g_with
  double habit_log_likelihood_ratio = 0.0;  // nats per action, with - without
  double win_rate_held_out = 0.0;           // g_without
  double win_rate_in_task = 0.0;            // g_with

  HPN_JSON_FIELDS(CrossTaskFigures,
                  physics_mse_ratio, gt_feasible_held_out, gt_feasible_in_task, habit_mse_ratio,
                  habit_log_likelihood_ratio, win_rate_held_out, win_rate_in_task)
};

// A figure read with the task (in_task) and without it (held_out).
struct WithAndWithout {
  double in_task = 0.0, held_out = 0.0;

  HPN_JSON_FIELDS(WithAndWithout, in_task, held_out)
};

struct CrossTaskRecord : CrossTaskFigures {
  int task = 0;
  std::string task_name;
  int64_t test_episodes = 0, train_episodes = 0;
  WithAndWithout physics_mse, habit_mse, habit_log_likelihood, mass_lift;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using R = CrossTaskRecord;
    return std::tuple_cat(CrossTaskFigures::Fields(),
                          std::tuple{JsonField{"task", &R::task}, JsonField{"task_name", &R::task_name},
                                     JsonField{"test_episodes", &R::test_episodes},
                                     JsonField{"train_episodes", &R::train_episodes},
                                     JsonField{"physics_mse", &R::physics_mse}, JsonField{"habit_mse", &R::habit_mse},
                                     JsonField{"habit_log_likelihood", &R::habit_log_likelihood},
                                     JsonField{"mass_lift", &R::mass_lift}});
  }
};

// One seed: each held-out task's record, and their means over the tasks.
struct CrossTaskRun : CrossTaskFigures {
  std::vector<CrossTaskRecord> tasks;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple_cat(CrossTaskFigures::Fields(), std::tuple{JsonField{"tasks", &CrossTaskRun::tasks}});
  }
};

// Throws std::invalid_argument for fewer than two tasks or two operators, a task named
// twice, or an operator with fewer than two episodes of a held-out task or too few of the
// others.
CrossTaskRun CrossTask(const Dataset& data, const CrossTaskOptions& options, const StudyContext& context = {});

// kind "cross_task" over `seeds` (scope training: the halves, the models, the trials).
// Progress: "cross_task" in trained model sets.
SeededRuns<CrossTaskRun> CrossTaskOverSeeds(const Dataset& data, CrossTaskOptions options,
                                            const std::vector<uint64_t>& seeds, const StudyContext& context = {});

// The same over pipeline seeds: each seed draws its own world from `world` first. Task j
// of one world is not task j of another, so the per-task records stay in per_seed only.
SeededRuns<CrossTaskRun> CrossTaskOverWorlds(const StudyWorldOptions& world, CrossTaskOptions options,
                                             const std::vector<uint64_t>& seeds, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_CROSS_TASK_STUDY_H_
