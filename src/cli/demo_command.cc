// hpn demo: the main job on the embedded arm7 world.
//
//   1. generate the default arm7 corpus; split its episodes into train and test
//   2. train the physics f (residual MLP) and the habit models g_k (per operator, pooled)
//   3. shuffle ratio of f on the test set (PROTOCOL §3)
//   4. reverse scoring on the test set over seeds 0, 1, 2 (PROTOCOL §2)
//   5. print the summary table and write the report and the models
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/inference/interventions.h"
#include "hpn/models/arm7_world.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "hpn/split.h"
#include "hpn/version.h"
#include "options.h"
#include "scoring.h"

namespace hpn::cli {

namespace {

std::function<void(const models::TrainProgress&)> EpochBar(ProgressBar* bar) {
  return [bar](const models::TrainProgress& p) {
    bar->Update(p.epoch, "loss " + std::to_string(p.train_loss));
  };
}

}  // namespace

int RunDemo(const Args& args) {
  std::string out_dir;
  uint64_t seed = 0;
  int epochs = 40, trials = 1000;
  po::options_description options("options");
  options.add_options()
      ("seed", po::value(&seed)->default_value(0), "seed of the world and the split")
      ("out-dir", po::value(&out_dir)->default_value("hpn_demo"),
       "folder for the data, the models and report.json")
      ("epochs", po::value(&epochs)->default_value(epochs), "training epochs for f and g")
      ("trials", po::value(&trials)->default_value(trials), "reverse-scoring trials per seed")
      ("quiet,q", "print only the summary table");
  po::variables_map values;
  if (!ParseOptions("demo", "[--seed S] [--out-dir DIR]", args, options, values)) return 0;
  const bool quiet = values.count("quiet") > 0;
  const auto start = std::chrono::steady_clock::now();
  auto step = [&](const char* what) {
    if (!quiet) {
      std::printf("%s\n", what);
      std::fflush(stdout);
    }
  };
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);

  step("[1/5] generating the arm7 world and splitting its episodes 75/25");
  const Dataset data = models::GenerateArm7(models::Arm7Options{}, seed);
  const DatasetSplit split = Split(data, SplitAxis::kEpisode, 0.25, seed);
  WriteDataset(data, dir / "arm7.h5");
  WriteDataset(split.train, dir / "train.h5");
  WriteDataset(split.test, dir / "test.h5");

  step("[2/5] training f (residual MLP 256-256) and the habit models (64-64)");
  models::DynamicsTraining f_training;
  f_training.train.epochs = epochs;
  f_training.train.seed = seed;
  models::DynamicsFit f;
  {
    ProgressBar bar("  f", epochs, !quiet);
    f_training.train.progress = EpochBar(&bar);
    f = models::FitDynamicsModel(split.train, {models::DynamicsKind::kResidual, {256, 256}}, f_training);
  }
  models::HabitTraining g_training;
  g_training.train.epochs = epochs;
  g_training.train.seed = seed;
  const models::HabitModel habits = models::FitHabitModel(split.train, {}, g_training).model;
  models::HabitSpec pooled_spec;
  pooled_spec.pooled = true;
  const models::HabitModel pooled = models::FitHabitModel(split.train, pooled_spec, g_training).model;
  f_training.train.progress = nullptr;
  g_training.train.progress = nullptr;
  models::SaveDynamicsModel(f.model, {{"command", "demo"}, {"config", f_training.ToJson()}},
                            dir / "dynamics.json");
  models::SaveHabitModel(habits, {{"command", "demo"}, {"config", g_training.ToJson()}},
                         dir / "habits.json");
  models::SaveHabitModel(pooled, {{"command", "demo"}, {"config", g_training.ToJson()}},
                         dir / "pooled_habits.json");

  step("[3/5] shuffle ratio of f on the test episodes");
  const inference::InterventionRatio shuffle =
      inference::ShuffleRatio(f.model, split.test.Flatten(), seed);

  step("[4/5] reverse scoring on the test episodes, seeds 0, 1, 2");
  inference::ReverseScoringOptions scoring;
  scoring.num_trials = trials;
  const std::vector<uint64_t> seeds = {0, 1, 2};
  SeededScoring result = ScoreOverSeeds(f.model, habits, &pooled, split.test, scoring, seeds, quiet);

  step("[5/5] report");
  nlohmann::json& r = result.report;
  r["command"] = "demo";
  r["hpn_version"] = HPN_VERSION_STRING;
  r["world_seed"] = seed;
  r["world"] = nlohmann::json::parse(data.metadata.world_config_json);
  r["config"]["dynamics"] = f_training.ToJson();
  r["config"]["habits"] = g_training.ToJson();
  r["ratios"] = {{"shuffle", shuffle.ratio}};
  r["mse"] = {{"true", shuffle.mse_true}, {"shuffle", shuffle.mse_intervened}};
  r["dataset"] = SummarizeDataset(data);
  WriteJsonReport(r, dir / "report.json");

  const nlohmann::json& s = r["std"];
  auto row = [&](const char* name, const nlohmann::json& mean, const nlohmann::json& sd) {
    std::printf("  %-34s %8.3f +/- %.3f\n", name, mean.get<double>(), sd.get<double>());
  };
  std::printf("\nhpn demo: arm7 (seed %llu), %lld transitions, %d operators; test %lld transitions\n",
              static_cast<unsigned long long>(seed), static_cast<long long>(data.num_transitions()),
              data.metadata.num_operators(), static_cast<long long>(split.test.num_transitions()));
  std::printf("  %-34s %8.1f x   (MSE %.3g vs %.3g)\n", "shuffle ratio", shuffle.ratio,
              shuffle.mse_intervened, shuffle.mse_true);
  std::printf("  reverse scoring, M = %d candidates (%s), %d trials x 3 seeds:\n",
              scoring.candidates.num_candidates, "dataset, shuffled, feasible", trials);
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
  std::printf("  %-34s %8.3f   (chance %.3f)\n", "operator id top1 (per episode)",
              r["operator_id_top1"].get<double>(), r["chance"].get<double>());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nwrote %s (and arm7.h5, train.h5, test.h5, dynamics.json, habits.json, "
              "pooled_habits.json) in %.0f s\n",
              (dir / "report.json").c_str(), seconds);
  return 0;
}

}  // namespace hpn::cli
