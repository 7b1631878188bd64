// hpn pixel train|eval (pixel_model_commands.cc) and
// hpn pixel intervene|multistep|adapt|score: the nuisance readouts of docs/method.md §7 on
// rendered frames of a world with a camera scene (--world: arm7, stack), each repeated
// over whole-pipeline seeds (world, rendering,
// split, training, draws). The rendered corpora go to --work-dir (kept, and read again
// by the next subcommand whose world and rendering match) or a temporary folder.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "commands.h"
#include "flags.h"
#include "hpn/report.h"
#include "hpn/studies/pixel_studies.h"
#include "model_flags.h"
#include "pixel_commands.h"
#include "hpn/studies/progress_bars.h"

namespace hpn::cli {

namespace {

// The options every pixel subcommand shares: the corpus, the rendering, the model's
// training. --quick starts from the tests' size (PixelStudyOptions::Quick()).
struct PixelStudyFlags {
  studies::PixelStudyOptions options;
  std::string work_dir, out;
  SeedsFlags seeds{"0,1,2"};
  int operators = 0, tasks = 0, episodes = 0, steps = 0;

  void Add(Flags& flags) {
    models::PixelTraining& t = options.training;
    flags.Add("world", &options.world, "a world with a camera scene: arm7 or stack")
        .Switch("quick", "start from the tests' size: the world's quick size with 2 episodes per (operator, task) "
                         "(arm7: 4 x 2 x 2 episodes of 60 steps) at 32 x 32, a narrower network")
        .Optional("operators", &operators, "operators (default: the world's)", "num_operators")
        .Optional("tasks", &tasks, "tasks (default: the world's)", "num_tasks")
        .Optional("episodes", &episodes, "episodes per (operator, task); at least 2 (default 2)", "episodes_per_operator_task")
        .Optional("steps", &steps, "steps per episode (default: the world's)", "steps_per_episode")
        .Add("image-size", &options.rendering.options.image_size, "frame side, px", "image_size")
        .Add("epochs", &t.epochs, "pixel model epochs")
        .Add("batch-size", &t.batch_size, "pixel model minibatch", "batch_size")
        .Add("lr", &t.learning_rate, "Adam learning rate", "learning_rate")
        .Add("hinge", &t.hinge_weight, "wrong-action hinge weight (0: off)", "hinge_weight")
        .Add("hinge-margin", &t.hinge_margin, "wrong-action hinge margin", "hinge_margin")
        .Add("appearance-weight", &t.appearance_weight,
             "appearance-consistency weight on Enc (0: off; renders the training states again under new c)",
             "appearance_weight")
        .Add("motion-quantile", &t.motion_quantile, "train and evaluate transitions at or above this |j' - j| quantile",
             "motion_quantile")
        .Add("test-fraction", &options.test_fraction, "episodes held out", "test_fraction")
        .Optional("work-dir", &work_dir, "folder for the rendered corpora (kept and reused); default: a temporary one")
        .Required("out", &out, "report to write (JSON; - for standard output)")
        .Switch("quiet,q", "no progress bar");
    seeds.Add(flags, " (pipeline seeds)");
  }

  // Whether --quick was given: its size becomes the defaults of the flags not given, so
  // it is looked for (with --world, whose quick size it is) before the flags are bound.
  static bool Quick(const Args& args) {
    for (const std::string& a : args) {
      if (a == "--quick") return true;
    }
    return false;
  }
  static std::string World(const Args& args) {
    for (size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--world" && i + 1 < args.size()) return args[i + 1];
      if (args[i].starts_with("--world=")) return args[i].substr(8);
    }
    return "arm7";
  }

  void Finish(const Flags& flags) {
    for (const auto& [flag, key, value] : {std::tuple{"operators", "num_operators", operators},
                                           std::tuple{"tasks", "num_tasks", tasks},
                                           std::tuple{"episodes", "episodes_per_operator_task", episodes},
                                           std::tuple{"steps", "steps_per_episode", steps}}) {
      if (flags.Given(flag)) options.world_options[key] = value;
    }
    options.seeds = seeds.Seeds(flags);
    options.work_dir = work_dir;
    // The baselines follow the joint-primary model's network and budget.
    options.baseline.network = options.training.network;
    options.baseline.epochs = options.training.epochs;
    options.baseline.batch_size = options.training.batch_size;
    options.baseline.learning_rate = options.training.learning_rate;
    options.baseline.motion_quantile = options.training.motion_quantile;
    flags.CheckOutput("out", out);
  }
};

template <typename T>
using Study = studies::SeededRuns<T> (*)(const studies::PixelStudyOptions&, const studies::StudyContext&);

// Parses, runs `study` and writes its report; `extra` adds the subcommand's own flags
// and `summary` prints its one-line result.
template <typename T>
int RunPixelStudy(const Args& args, const std::string& name, const std::string& usage, Study<T> study,
                  const std::function<void(Flags&, studies::PixelStudyOptions&)>& extra,
                  const std::function<void(const Flags&, studies::PixelStudyOptions&)>& finish,
                  const std::type_identity_t<std::function<void(std::FILE*, const studies::SeededRuns<T>&)>>& summary) {
  PixelStudyFlags p;
  Flags flags("pixel " + name, usage);
  if (PixelStudyFlags::Quick(args)) {
    p.options = flags.CheckFlag("world", [&] { return studies::PixelStudyOptions::Quick(PixelStudyFlags::World(args)); });
  }
  p.Add(flags);
  extra(flags, p.options);
  if (!flags.Parse(args)) return 0;
  p.Finish(flags);
  finish(flags, p.options);
  flags.Check([&] { p.options.Validate(); });
  studies::ProgressBars bars(!flags.Given("quiet"));
  const studies::SeededRuns<T> runs = flags.Check([&] { return study(p.options, bars.Context("pixel " + name)); });
  WriteJsonReport(runs.report, p.out);
  if (!flags.Given("quiet")) {
    std::FILE* stream = Flags::SummaryStream(p.out);
    summary(stream, runs);
    std::fprintf(stream, "wrote %s\n", p.out.c_str());
  }
  return 0;
}

int RunPixelIntervene(const Args& args) {
  std::string weights;
  return RunPixelStudy(
      args, "intervene", "[--quick] [--appearance-weights 0,0.1,1] [options] --out R", studies::RunPixelNuisanceStudy,
      [&](Flags& flags, studies::PixelStudyOptions&) {
        flags.Switch("no-baselines", "skip the latent-consistency-only and entangled baselines")
            .Optional("appearance-weights", &weights,
                      "comma list: the curve over the appearance-consistency weight (the model trained again at each)");
      },
      [&](const Flags& flags, studies::PixelStudyOptions& o) {
        o.baselines = !flags.Given("no-baselines");
        o.appearance_weights = ParseNonNegativeList(flags, "appearance-weights", weights);
      },
      [](std::FILE* out, const studies::SeededRuns<studies::PixelNuisanceRun>& runs) {
        using studies::PixelNuisanceRun, studies::BaselineReadout, studies::AppearanceCurvePoint;
        const auto mean = [&runs](const auto& figure) { return runs.Mean(figure); };
        std::fprintf(out, "joint-primary: wrong_action %s, appearance %s, second_camera %s; sensitivity appearance %s vs wrong_action %s\n",
                     Figure(mean([](const PixelNuisanceRun& r) { return r.ratios.wrong_action; })).c_str(),
                     Figure(mean([](const PixelNuisanceRun& r) { return r.ratios.appearance; })).c_str(),
                     Figure(mean([](const PixelNuisanceRun& r) { return r.ratios.second_camera; })).c_str(),
                     Figure(mean([](const PixelNuisanceRun& r) { return r.sensitivity.appearance; })).c_str(),
                     Figure(mean([](const PixelNuisanceRun& r) { return r.sensitivity.wrong_action; })).c_str());
        const PixelNuisanceRun& first = runs.runs.front();
        const double own_share = mean(&PixelNuisanceRun::encoder_appearance_share);
        if (first.baselines) {
          for (const models::PixelBaseline kind : {models::PixelBaseline::kLatentOnly, models::PixelBaseline::kEntangled}) {
            const std::string name = models::ToString(kind);
            const auto baseline = [&](const PixelNuisanceRun& r) -> const BaselineReadout& { return r.baselines->at(name); };
            std::fprintf(out, "%s: wrong_action %s, encoder appearance share %s (joint-primary %s)\n", name.c_str(),
                         Figure(mean([&](const PixelNuisanceRun& r) { return baseline(r).ratios.wrong_action; })).c_str(),
                         Figure(mean([&](const PixelNuisanceRun& r) { return baseline(r).encoder_appearance_share; })).c_str(),
                         Figure(own_share).c_str());
          }
        }
        if (first.appearance_curve) {
          for (const double weight : first.AppearanceWeights()) {
            const std::string key = studies::AppearanceCurveKey(weight);
            const auto at = [&](const PixelNuisanceRun& r) -> const AppearanceCurvePoint& {
              return r.appearance_curve->at(key);
            };
            std::fprintf(out, "appearance weight %g: wrong_action %s, sensitivity appearance %s, encoder appearance share %s\n",
                         weight, Figure(mean([&](const PixelNuisanceRun& r) { return at(r).ratios.wrong_action; })).c_str(),
                         Figure(mean([&](const PixelNuisanceRun& r) { return at(r).sensitivity.appearance; })).c_str(),
                         Figure(mean([&](const PixelNuisanceRun& r) { return at(r).encoder_appearance_share; })).c_str());
          }
        }
      });
}

int RunPixelMultistep(const Args& args) {
  std::string horizons = "1,5,10";
  return RunPixelStudy(
      args, "multistep", "[--quick] [--horizons 1,5,10] [options] --out R", studies::RunPixelMultistepStudy,
      [&](Flags& flags, studies::PixelStudyOptions& o) {
        flags.Add("horizons", &horizons, "comma list of horizons H")
            .Add("windows", &o.max_windows, "windows per horizon (at most)", "max_windows");
      },
      [&](const Flags& flags, studies::PixelStudyOptions& o) { o.horizons = ParseIntList(flags, "horizons", horizons, 1); },
      [](std::FILE* out, const studies::SeededRuns<studies::PixelMultistepRun>& runs) {
        using studies::PixelMultistepRun;
        for (const int h : runs.runs.front().horizons) {
          const std::string k = std::to_string(h);
          std::fprintf(out, "H %s: wrong_action %s, appearance %s\n", k.c_str(),
                       Figure(runs.Mean([&](const PixelMultistepRun& r) { return r.wrong_action_ratio.at(k); })).c_str(),
                       Figure(runs.Mean([&](const PixelMultistepRun& r) { return r.appearance_ratio.at(k); })).c_str());
        }
      });
}

int RunPixelAdapt(const Args& args) {
  std::string shots;
  return RunPixelStudy(
      args, "adapt", "[--quick] [--shots 16,32,64,128] [options] --out R", studies::RunPixelAdaptationStudy,
      [&](Flags& flags, studies::PixelStudyOptions& o) {
        flags.Optional("shots", &shots, "comma list of budgets N (default 16,32,64,128; --quick 16,32,64)")
            .Add("adaptation-operators", &o.adaptation_operators, "operators held out for adaptation", "adaptation_operators")
            .Add("adapt-steps", &o.adaptation.steps, "Adam steps of every adaptation, whatever N", "steps");
      },
      [&](const Flags& flags, studies::PixelStudyOptions& o) {
        if (flags.Given("shots")) o.shots = ParseIntList(flags, "shots", shots, 2);
      },
      [](std::FILE* out, const studies::SeededRuns<studies::PixelAdaptationRun>& runs) {
        using studies::PixelAdaptationRun;
        using models::AdaptationRegime;
        const auto mse = [&runs](AdaptationRegime regime, int n) {
          return Figure(runs.Mean([&](const PixelAdaptationRun& r) { return r.At(regime, n); }), "%.4f");
        };
        for (const int n : runs.runs.front().shots) {
          std::fprintf(out, "N %d: freeze %s, finetune %s, scratch %s\n", n, mse(AdaptationRegime::kFreeze, n).c_str(),
                       mse(AdaptationRegime::kFinetune, n).c_str(), mse(AdaptationRegime::kScratch, n).c_str());
        }
        std::fprintf(out, "zero-shot %s, oracle %s (next-joint MSE, rad^2)\n",
                     Figure(runs.Mean(&PixelAdaptationRun::zero_shot), "%.4f").c_str(),
                     Figure(runs.Mean(&PixelAdaptationRun::oracle), "%.2g").c_str());
      });
}

int RunPixelScore(const Args& args) {
  return RunPixelStudy(
      args, "score", "[--quick] [--trials T] [--candidates M] [options] --out R", studies::RunPixelScoringStudy,
      [](Flags& flags, studies::PixelStudyOptions& o) {
        flags.Add("trials", &o.scoring.num_trials, "scoring trials per seed (every candidate of each is rendered)", "num_trials")
            .Add("candidates", &o.scoring.candidates.num_candidates, "candidates M per trial, truth included", "num_candidates")
            .Add("lambda", &o.scoring.lambda, "habit weight");
      },
      [](const Flags&, studies::PixelStudyOptions&) {},
      [](std::FILE* out, const studies::SeededRuns<studies::PixelScoringRun>& runs) {
        using studies::PixelScoringFigures, studies::PixelScoringRun;
        for (const auto physics : {&PixelScoringRun::pixel, &PixelScoringRun::proprio}) {
          const auto mean = [&](auto x) {
            return Figure(runs.Mean([&](const PixelScoringRun& r) { return r.*physics.*x; }));
          };
          std::fprintf(out, "%s: mass_gt physics only %s, correct habit %s; lift %s; win rate %s\n",
                       physics == &PixelScoringRun::pixel ? "pixel" : "proprio",
                       mean(&PixelScoringFigures::mass_physics_only).c_str(),
                       mean(&PixelScoringFigures::mass_correct_habit).c_str(), mean(&PixelScoringFigures::mass_lift).c_str(),
                       mean(&PixelScoringFigures::win_rate).c_str());
        }
      });
}

}  // namespace

int RunPixel(const Args& args) {
  static const std::vector<Subcommand> subcommands = {
      {"adapt", RunPixelAdapt, "low-shot adaptation to held-out operators: freeze, finetune, scratch"},
      {"eval", RunPixelEval, "a pixel model file's next-joint error on a rendered dataset (true, shuffled actions, do(c))"},
      {"intervene", RunPixelIntervene, "do(c), the second camera and wrong actions, with the two baselines"},
      {"multistep", RunPixelMultistep, "the pixel model unrolled H steps: wrong actions and do(c)"},
      {"score", RunPixelScore, "reverse scoring with l_phys read through the pixel model"},
      {"train", RunPixelTrain, "train the joint-primary pixel model on a rendered dataset; write a model file"},
  };
  return RunSubcommand("pixel", subcommands, args);
}

}  // namespace hpn::cli
