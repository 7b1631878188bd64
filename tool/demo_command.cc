// hpn demo: the main job on the embedded arm7 world (RunReverseScoringStudy); --world W
// runs it on another registered world (stack: MuJoCo, contact), with its options as flags.
//
//   1. generate the world's default corpus; split its episodes into train and test
//   2. train the physics f (residual MLP) and the habit models g_k (per operator, pooled)
//   3. shuffle ratio of f on the test set (docs/method.md §3)
//   4. reverse scoring on the test set over seeds 0, 1, 2 (docs/method.md §2)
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
#include "hpn/studies/progress_bars.h"
#include "scoring_flags.h"
#include "scoring_summary.h"
#include "training_flags.h"
#include "world_flags.h"

namespace hpn::cli {

int RunDemo(const Args& args) {
  std::string out_dir = "hpn_demo";
  uint64_t seed = 0;
  int epochs = 40;
  studies::ReverseScoringStudyOptions study;
  std::string generators = studies::kDefaultGenerators;
  Flags flags("demo", "[--world W] [--seed S] [--out-dir DIR] [--quick] [world and scoring options]");
  WorldFlags world_flags;
  world_flags.Add(flags);
  flags.Add("seed", &seed, "seed of the world, the split and the models")
      .Add("out-dir", &out_dir, "folder for the data, the models and report.json")
      .Add("epochs", &epochs, "training epochs for f and g")
      .Switch("quick", "the world's small size (arm7: 4 operators, 2 tasks; f 64-64, 200 trials): seconds, for a first "
                       "look")
      .Switch("quiet,q", "print only the summary table");
  const studies::ScoringTargets scoring_targets{&study.scoring, &study.intervals, &generators};
  AddScoringFlags(flags, scoring_targets);
  std::string precision(hpn::ToString(study.world.f_training.train.precision));
  flags.Add("precision", &precision, "arithmetic of f's and g's fits: float32 or float64 (slower; for checks)");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path dir(out_dir);

  const bool quick = flags.Given("quick");
  const std::string& world = world_flags.world();
  study.world = flags.CheckFlag("world", [&] {
    return quick ? studies::StudyWorldOptions::Quick(world) : studies::StudyWorldOptions::Default(world);
  });
  if (quick && flags.Defaulted("trials")) study.scoring.num_trials = 200;
  const std::unique_ptr<worlds::World> made = world_flags.Make(flags, study.world.world_options);
  if (made->sizes().num_episodes() == 0) flags.Fail("--world " + world + " has no corpus to generate (imported data)");
  study.world.world_options = made->options();
  study.world.f_training.train.epochs = epochs;
  study.world.habit_training.train.epochs = epochs;
  study.world.f_training.train.precision = study.world.habit_training.train.precision = PrecisionFlag(flags, precision);
  study.world_seed = seed;
  flags.Check([&] { study.world.Validate(); });
  ApplyScoringFlags(flags, scoring_targets);
  std::filesystem::create_directories(dir);
  if (!quiet) {
    std::printf("generating %s (seed %llu%s), training f (residual MLP %s) and the habit models (64-64), "
                "scoring the test episodes over seeds 0, 1, 2\n",
                world.c_str(), static_cast<unsigned long long>(seed), quick ? ", quick" : "", quick ? "64-64" : "256-256");
    std::fflush(stdout);
  }
  studies::ProgressBars bars(!quiet);
  const studies::ReverseScoringStudy result = studies::RunReverseScoringStudy(study, bars.Context("demo"));
  const studies::StudyWorld& w = result.world;
  const std::string corpus = world + ".h5";  // arm7.h5, stack.h5, ...
  WriteDataset(w.data, dir / corpus);
  WriteDataset(w.split.train, dir / "train.h5");
  WriteDataset(w.split.test, dir / "test.h5");
  // Every model of the demo is trained with the world's seed.
  const nlohmann::json record = ModelRecord("demo", seed, study.ToJson(), (dir / "train.h5").string(), w.split.train);
  models::SaveDynamicsModel(*w.f, record, dir / "dynamics.json");
  models::SaveHabitModel(*w.habits, record, dir / "habits.json");
  models::SaveHabitModel(*w.pooled, record, dir / "pooled_habits.json");
  const nlohmann::json& r = result.scoring.report;
  WriteJsonReport(r, dir / "report.json");

  std::printf("\nhpn demo: %s (seed %llu), %lld transitions, %d operators; test %lld transitions\n",
              world.c_str(), static_cast<unsigned long long>(seed), static_cast<long long>(w.data.num_transitions()),
              w.data.metadata.num_operators(), static_cast<long long>(w.split.test.num_transitions()));
  const inference::InterventionRatio& shuffle = result.shuffle.front();
  std::printf("shuffle ratio of f: %.1f x (MSE %.3g vs %.3g)\n", shuffle.ratio, shuffle.mse_intervened,
              shuffle.mse_true);
  // The demo keeps one world and redraws trials and candidates per seed (std_over
  // "candidates"); the reverse_scoring notebook repeats the whole pipeline.
  PrintScoringSummary(stdout, result.scoring);
  PrintReportWarnings(r);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nwrote %s (and %s, train.h5, test.h5, dynamics.json, habits.json, pooled_habits.json) in %.0f s\n",
              (dir / "report.json").c_str(), corpus.c_str(), seconds);
  return 0;
}

}  // namespace hpn::cli
