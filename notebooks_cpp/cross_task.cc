// %% [markdown]
// # Cross-task transfer: does a habit (and the physics) carry to a task it never saw?
//
// docs/method.md §3. For each task j in turn, half of every operator's task-j episodes are
// held out (T_j). Habit models trained with T_j's task (the other half of it) and without
// it (the other tasks only) are read on T_j: the action MSE ratio without / with, the
// log-likelihood ratio per action, and the reverse-scoring win rate of the correct
// operator's prior over a wrong one, both scored with the f trained with the task (so the
// habit, not the physics, is what is held out). Beside it, the physics: f trained without task j against f
// trained with it, its MSE ratio and gt_feasible (the share of T_j's true transitions inside
// each f's 99% feasible set). The models trained with the task see as many episodes of each
// operator as those without it (a few other-task episodes are left out), and both share
// their seeds. The paper finds cross-task habit transfer inconclusive (win rate about 57%,
// ratio near 1: "weak").
//
// Run: `cross_task [--seed S] [--quick] [--out DIR]`.

// %%
#include "hpn/studies/cross_task_study.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("cross_task",
             "# Cross-task transfer\n\nLeave one task out, for the habits and for the physics (docs/method.md §3); "
             "mean +/- std over pipeline seeds S, S+1, S+2 (each draws its own world).") {
  using hpn::notebook::Format;
  using hpn::notebook::FormatMeanStd;

  // %% [markdown]
  // ## 1. Every task held out in turn, over pipeline seeds

  // %%
  hpn::studies::CrossTaskOptions options;
  if (nb.quick()) options.scoring.num_trials = 200;
  using hpn::studies::CrossTaskFigures, hpn::studies::CrossTaskRecord, hpn::studies::CrossTaskRun;
  const hpn::studies::SeededRuns<CrossTaskRun> study = hpn::studies::CrossTaskOverWorlds(
      nb.world_options(), options, {nb.seed(), nb.seed() + 1, nb.seed() + 2}, nb.context());
  nb.Record(study.report);

  // %% [markdown]
  // ## 2. The readouts, per task and over tasks

  // %%
  std::vector<std::vector<std::string>> rows;
  const auto row = [&](const std::string& name, double CrossTaskFigures::*figure, const std::string& reference) {
    rows.push_back({name, FormatMeanStd(study.Summary(figure)), reference});
  };
  row("habit action MSE ratio, without / with the task", &CrossTaskFigures::habit_mse_ratio, "near 1");
  row("habit log-likelihood ratio per action, with - without (nats)", &CrossTaskFigures::habit_log_likelihood_ratio, "-");
  row("win rate on the held-out task, g without it", &CrossTaskFigures::win_rate_held_out, "about 0.57");
  row("win rate on the held-out task, g with it", &CrossTaskFigures::win_rate_in_task, "-");
  row("physics MSE ratio, f without / with the task", &CrossTaskFigures::physics_mse_ratio, "-");
  row("gt_feasible, f without the task", &CrossTaskFigures::gt_feasible_held_out, "-");
  row("gt_feasible, f with the task", &CrossTaskFigures::gt_feasible_in_task, "0.99 (F's coverage)");
  nb.Table({"readout (mean over tasks)", "hpn", "paper / expected"}, rows);

  // Per task only within a seed: task j of one world has nothing to do with task j of another.
  std::vector<std::vector<double>> csv;
  std::vector<std::string> labels;
  std::vector<double> habit, physics;
  for (size_t i = 0; i < study.runs.size(); ++i) {
    const uint64_t seed = study.seeds[i];
    for (const CrossTaskRecord& t : study.runs[i].tasks) {
      labels.push_back("s" + std::to_string(seed) + " t" + std::to_string(t.task));
      habit.push_back(t.habit_mse_ratio);
      physics.push_back(t.physics_mse_ratio);
      csv.push_back({static_cast<double>(seed), static_cast<double>(t.task), t.habit_mse_ratio,
                     t.habit_log_likelihood_ratio, t.win_rate_held_out, t.win_rate_in_task, t.physics_mse_ratio,
                     t.gt_feasible_held_out, t.gt_feasible_in_task});
    }
  }
  nb.Csv("tasks.csv",
         {"seed", "task", "habit_mse_ratio", "habit_log_likelihood_ratio", "win_rate_held_out", "win_rate_in_task",
          "physics_mse_ratio", "gt_feasible_held_out", "gt_feasible_in_task"},
         csv);
  nb.BarPlot("habit_ratio.svg", "Habit action MSE on the held-out task, without / with it (per seed s and task t)",
             "MSE ratio", labels, habit, {}, true);
  nb.BarPlot("physics_ratio.svg", "f's MSE on the held-out task, without / with it (per seed s and task t)", "MSE ratio",
             labels, physics, {}, true);

  // %% [markdown]
  // ## 3. What it says

  // %%
  const CrossTaskFigures means = hpn::studies::ReadCrossTask(study);
  const hpn::studies::Outcome habit_outcome = hpn::studies::CrossTaskHabitOutcome(means);
  const hpn::studies::Outcome physics_outcome = hpn::studies::CrossTaskPhysicsOutcome(means);
  nb.json()["outcome"] = {{"level", habit_outcome.level}, {"physics_level", physics_outcome.level}};
  nb.Markdown("**Outcome, habits (" + habit_outcome.level + ").** " + habit_outcome.reason + "\n\n**Outcome, physics (" +
              physics_outcome.level + ").** " + physics_outcome.reason);
}
