// hpn demo: the main job on the embedded arm7 world (RunReverseScoringStudy).
//
//   1. generate the default arm7 corpus; split its episodes into train and test
//   2. train the physics f (residual MLP) and the habit models g_k (per operator, pooled)
//   3. shuffle ratio of f on the test set (PROTOCOL §3)
//   4. reverse scoring on the test set over seeds 0, 1, 2 (PROTOCOL §2)
//   5. print the summary table and write the report, the data and the models
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "flags.h"
#include "model_flags.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunDemo(const Args& args) {
  std::string out_dir = "hpn_demo";
  uint64_t seed = 0;
  int epochs = 40, trials = 1000;
  Flags flags("demo", "[--seed S] [--out-dir DIR] [--quick]");
  flags.Add("seed", &seed, "seed of the world, the split and the models")
      .Add("out-dir", &out_dir, "folder for the data, the models and report.json")
      .Add("epochs", &epochs, "training epochs for f and g")
      .Add("trials", &trials, "reverse-scoring trials per seed", "num_trials")
      .Switch("quick", "a small world (4 operators, 2 tasks; f 64-64, 200 trials): seconds, for a first look")
      .Switch("quiet,q", "print only the summary table");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);

  const bool quick = flags.Given("quick");
  studies::ReverseScoringStudyOptions study;
  if (quick) {
    study.world = studies::StudyWorldOptions::Quick();
    if (flags.Defaulted("trials")) trials = 200;
  }
  study.world.f_training.train.epochs = epochs;
  study.world.habit_training.train.epochs = epochs;
  study.scoring.num_trials = trials;
  study.world_seed = seed;
  flags.Check([&] {
    study.world.Validate();
    study.scoring.Validate();
  });
  if (!quiet) {
    std::printf("generating arm7 (seed %llu%s), training f (residual MLP %s) and the habit models (64-64), "
                "scoring the test episodes over seeds 0, 1, 2\n",
                static_cast<unsigned long long>(seed), quick ? ", quick" : "", quick ? "64-64" : "256-256");
    std::fflush(stdout);
  }
  ProgressBars bars(!quiet);
  const studies::ReverseScoringStudy result = studies::RunReverseScoringStudy(study, bars.Context("demo"));
  const studies::StudyWorld& w = result.world;
  WriteDataset(w.data, dir / "arm7.h5");
  WriteDataset(w.split.train, dir / "train.h5");
  WriteDataset(w.split.test, dir / "test.h5");
  const nlohmann::json record = {
      {"command", "demo"}, {"config", study.ToJson()}, {"dataset", TrainingDataRecord(dir / "train.h5", w.split.train)}};
  models::SaveDynamicsModel(*w.f, record, dir / "dynamics.json");
  models::SaveHabitModel(*w.habits, record, dir / "habits.json");
  models::SaveHabitModel(*w.pooled, record, dir / "pooled_habits.json");
  const nlohmann::json& r = result.report;
  WriteJsonReport(r, dir / "report.json");

  const nlohmann::json& s = r["std"];
  auto row = [&](const char* name, const nlohmann::json& mean, const nlohmann::json& sd) {
    std::printf("  %-34s %8s +/- %s\n", name, Figure(mean).c_str(), Figure(sd).c_str());
  };
  std::printf("\nhpn demo: arm7 (seed %llu), %lld transitions, %d operators; test %lld transitions\n",
              static_cast<unsigned long long>(seed), static_cast<long long>(w.data.num_transitions()),
              w.data.metadata.num_operators(), static_cast<long long>(w.split.test.num_transitions()));
  std::printf("  %-34s %8.1f x   (MSE %.3g vs %.3g)\n", "shuffle ratio", r["ratios"]["shuffle"].get<double>(),
              r["mse"]["shuffle"].get<double>(), r["mse"]["true"].get<double>());
  std::printf("  reverse scoring, M = %d candidates (%s), %d trials x 3 seeds:\n",
              study.scoring.candidates.num_candidates, "dataset, shuffled, feasible", trials);
  row("mass on true past: physics only", r["mass_gt"]["physics_only"], s["mass_gt"]["physics_only"]);
  row("mass on true past: correct habit", r["mass_gt"]["correct_habit"], s["mass_gt"]["correct_habit"]);
  row("mass on true past: wrong habit", r["mass_gt"]["wrong_habit"], s["mass_gt"]["wrong_habit"]);
  row("mass on true past: pooled habit", r["mass_gt"]["pooled_habit"], s["mass_gt"]["pooled_habit"]);
  row("mass lift (correct - physics)", r["mass_lift"], s["mass_lift"]);
  row("win rate (correct vs wrong prior)", r["win_rate"], s["win_rate"]);
  row("top1: physics only", r["top1"]["physics_only"], s["top1"]["physics_only"]);
  row("top1: correct habit", r["top1"]["correct_habit"], s["top1"]["correct_habit"]);
  std::printf("  %-34s %8.3f\n", "top1 chance (1/M)", r["top1"]["chance"].get<double>());
  row("true past feasible (chi2 99%)", r["gt_feasible"], s["gt_feasible"]);
  std::printf("  %-34s %8.3f   (chance %.3f)\n", "operator id top1 (per episode)", r["operator_id_top1"].get<double>(),
              r["operator_id_chance"].get<double>());
  std::printf("  %-34s %8.0f\n", "solver failures (feasible / map)", r["solver_failures"].get<double>());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nwrote %s (and arm7.h5, train.h5, test.h5, dynamics.json, habits.json, pooled_habits.json) in %.0f s\n",
              (dir / "report.json").c_str(), seconds);
  return 0;
}

}  // namespace hpn::cli
