// hpn louo | cross-task | fingerprint: the readouts of docs/method.md §3 that hold out an
// operator or a task, or compare operators (LouoOverSeeds, CrossTaskOverSeeds,
// FingerprintOverSeeds).
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "hpn/report.h"
#include "hpn/studies/cross_task_study.h"
#include "hpn/studies/readout_studies.h"
#include "model_flags.h"
#include "hpn/studies/progress_bars.h"
#include "scoring_flags.h"

namespace hpn::cli {

int RunLouo(const Args& args) {
  std::string data_path, hidden = "64,64", operators_text, seeds_text = "0", out;
  models::LouoOptions louo;
  Flags flags("louo", "--data D [options] --out R");
  flags.Required("data", &data_path, "dataset (.h5 or .csv)")
      .Add("hidden", &hidden, "hidden widths of every f (residual MLP)")
      .Add("epochs", &louo.training.train.epochs, "training epochs")
      .Add("operators", &operators_text, "comma list of operators (default: all)")
      .Add("seeds", &seeds_text, "comma list of distinct seeds: mean and std")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "no progress bar or summary");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  louo.spec.hidden = ParseWidths(flags, "hidden", hidden);
  louo.operators = ParseIntList(flags, "operators", operators_text, 0);
  const std::vector<uint64_t> seeds = ParseSeeds(flags, "seeds", seeds_text);
  flags.Check([&] { louo.training.train.Validate(); });
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  for (int k : louo.operators) {
    if (k >= data.metadata.num_operators()) {
      flags.Fail("--operators names operator " + std::to_string(k) + ", but --data has " +
                 std::to_string(data.metadata.num_operators()));
    }
  }
  studies::ProgressBars bars(!quiet);
  studies::SeededRuns<models::LouoFigures> study =
      flags.Check([&] { return studies::LouoOverSeeds(data, louo, seeds, bars.Context("louo")); });
  study.report["config"]["data"] = data_path;
  WriteJsonReport(study.report, out);
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "louo: MSE / MSE_self: pooled others %sx, single other %sx; wrote %s\n",
                 Figure(study.Mean(&models::LouoFigures::ratio_pooled_others), "%.2f").c_str(),
                 Figure(study.Mean(&models::LouoFigures::ratio_single_other), "%.2f").c_str(), out.c_str());
  }
  return 0;
}

int RunCrossTask(const Args& args) {
  std::string data_path, f_hidden = "64,64", habit_hidden = "64,64", tasks_text, out;
  std::string generators = studies::kDefaultGenerators;
  studies::CrossTaskOptions options;
  SeedsFlags seeds("0");
  Flags flags("cross-task", "--data D [options] --out R");
  flags.Required("data", &data_path, "dataset with at least two tasks (.h5 or .csv)")
      .Add("tasks", &tasks_text, "comma list of the tasks held out in turn (default: all)")
      .Add("f-hidden", &f_hidden, "hidden widths of each f (residual MLP)")
      .Add("f-epochs", &options.f_training.train.epochs, "training epochs of each f")
      .Add("habit-hidden", &habit_hidden, "hidden widths of each operator's habit network")
      .Add("habit-epochs", &options.habit_training.train.epochs, "training epochs of the habit models");
  seeds.Add(flags, " (halves, models, trials)");
  const studies::ScoringTargets scoring_targets{&options.scoring, nullptr, &generators};
  AddScoringFlags(flags, scoring_targets);
  flags.Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "no progress bar or summary");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  options.f_spec.hidden = ParseWidths(flags, "f-hidden", f_hidden);
  options.habit_spec.hidden = ParseWidths(flags, "habit-hidden", habit_hidden);
  options.tasks = ParseIntList(flags, "tasks", tasks_text, 0);
  const std::vector<uint64_t> seed_list = seeds.Seeds(flags);
  ApplyScoringFlags(flags, scoring_targets);
  flags.Check([&] { options.Validate(); });
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  for (int j : options.tasks) {
    if (j >= data.metadata.num_tasks()) {
      flags.Fail("--tasks names task " + std::to_string(j) + ", but --data has " +
                 std::to_string(data.metadata.num_tasks()));
    }
  }
  studies::ProgressBars bars(!quiet);
  studies::SeededRuns<studies::CrossTaskRun> study = flags.Check(
      [&] { return studies::CrossTaskOverSeeds(data, options, seed_list, bars.Context("cross-task")); });
  study.report["config"]["data"] = data_path;
  WriteJsonReport(study.report, out);
  if (!quiet) {
    using studies::CrossTaskFigures;
    const auto mean = [&study](double CrossTaskFigures::*figure) { return study.Mean(figure); };
    std::fprintf(Flags::SummaryStream(out),
                 "cross-task: habit MSE ratio %sx, win rate %s held out (%s in task); f's MSE ratio %sx, gt_feasible "
                 "%s held out (%s in task); wrote %s\n",
                 Figure(mean(&CrossTaskFigures::habit_mse_ratio), "%.2f").c_str(),
                 Figure(mean(&CrossTaskFigures::win_rate_held_out), "%.3f").c_str(),
                 Figure(mean(&CrossTaskFigures::win_rate_in_task), "%.3f").c_str(),
                 Figure(mean(&CrossTaskFigures::physics_mse_ratio), "%.2f").c_str(),
                 Figure(mean(&CrossTaskFigures::gt_feasible_held_out), "%.3f").c_str(),
                 Figure(mean(&CrossTaskFigures::gt_feasible_in_task), "%.3f").c_str(), out.c_str());
  }
  return 0;
}

int RunFingerprint(const Args& args) {
  std::string data_path, habits_path, seeds_text = "0,1,2", out;
  Flags flags("fingerprint", "--data D --habits POOLED [options] --out R");
  flags.Required("data", &data_path, "episodes to classify (.h5 or .csv)")
      .Required("habits", &habits_path, "pooled habit model pi (hpn train habit --pooled)")
      .Add("seeds", &seeds_text, "comma list of distinct seeds (the scramble control)")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "no summary line");
  if (!flags.Parse(args)) return 0;
  const std::vector<uint64_t> seeds = ParseSeeds(flags, "seeds", seeds_text);
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  const models::HabitModel pooled = LoadHabitsFlag(flags, "habits", habits_path, HabitKind::kPooled);
  CheckFits(flags, pooled, "habits", data.metadata, "data");
  studies::SeededRuns<inference::FingerprintResult> study =
      flags.Check([&] { return studies::FingerprintOverSeeds(pooled, data, seeds, {"fingerprint", nullptr, &CurrentRanks()}); });
  study.report["config"]["data"] = data_path;
  study.report["config"]["habits"] = habits_path;
  WriteJsonReport(study.report, out);
  if (!flags.Given("quiet")) {
    using inference::FingerprintResult;
    std::fprintf(Flags::SummaryStream(out), "fingerprint accuracy %s vs majority %s; scramble %s; wrote %s\n",
                 Figure(study.Mean(&FingerprintResult::accuracy)).c_str(),
                 Figure(study.Mean(&FingerprintResult::majority)).c_str(),
                 Figure(study.Mean(&FingerprintResult::scramble)).c_str(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
