#include "hpn/studies/stack_studies.h"

#include <algorithm>
#include <mutex>
#include <string>

#include <tbb/parallel_for.h>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/worlds/world_registry.h"

namespace hpn::studies {

int EpochsForSteps(int64_t steps, int64_t transitions, int batch_size) {
  hpn::internal::CheckPositive("EpochsForSteps", "transitions", transitions);
  hpn::internal::CheckPositive("EpochsForSteps", "batch_size", batch_size);
  const int64_t batches = (transitions + batch_size - 1) / batch_size;
  return static_cast<int>(std::max<int64_t>(1, (steps + batches - 1) / batches));
}

StudyWorldOptions QuickStackStudyWorld() {
  StudyWorldOptions o = StudyWorldOptions::Quick("stack");
  o.f_training.train.epochs = 15;
  return o;
}

std::unique_ptr<worlds::ClosedLoop> ClosedLoopOf(const worlds::World& world, uint64_t seed, const char* study) {
  std::unique_ptr<worlds::ClosedLoop> loop = world.ClosedLoopOf(seed);
  if (!loop) {
    hpn::internal::ThrowInvalidArgument(study, "world", "is '" + world.name() + "', which has no closed loop.");
  }
  return loop;
}

nlohmann::json KernelReadoutOptions::ToJson() const {
  return {{"mix_alternatives", interventions.mix_alternatives}, {"predictive_spread", spread.ToJson()}};
}

KernelReadout KernelReadouts(inference::DynamicsView f, const TransitionTable& test, const KernelReadoutOptions& options) {
  const inference::InterventionRatio mix =
      inference::MixRatio(f, test, options.interventions.mix_alternatives, options.interventions.seed);
  const inference::InterventionRatio shuffle = inference::ShuffleRatio(f, test, options.interventions.seed);
  return {shuffle.mse_true, mix.ratio, shuffle.ratio, inference::MeasurePredictiveSpread(f, test, options.spread)};
}

void StackKernelStudyOptions::Validate() const {
  constexpr const char* kFunction = "StackKernelStudyOptions";
  stack.Validate();
  arm7.Validate();
  CheckSeeds(seeds);
  const int operators = stack.MakeWorld()->sizes().num_operators;
  if (held_out_operator >= operators) {
    hpn::internal::ThrowInvalidArgument(kFunction, "held_out_operator",
                                        "is " + std::to_string(held_out_operator) + ", but the world has " +
                                            std::to_string(operators) + " operators.");
  }
  if (budgets.empty() || regimes.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "budgets and regimes must not be empty.");
  for (const int n : budgets) hpn::internal::CheckPositive(kFunction, "budgets[]", n);
  hpn::internal::CheckPositive(kFunction, "rollout_horizon", rollout_horizon);
  adaptation.train.Validate();
  readouts.spread.Validate();
}

nlohmann::json StackKernelStudyOptions::ToJson() const {
  std::vector<std::string> names;
  for (models::AdaptationRegime r : regimes) names.push_back(models::ToString(r));
  return {{"stack", stack.ToJson()},
          {"arm7", arm7.ToJson()},
          {"held_out_operator", held_out_operator < 0 ? stack.MakeWorld()->sizes().num_operators - 1 : held_out_operator},
          {"budgets", budgets},
          {"regimes", names},
          {"adaptation", adaptation.ToJson()},
          {"rollout_horizon", rollout_horizon},
          {"readouts", readouts.ToJson()}};
}

StackKernelStudy RunStackKernelStudy(const StackKernelStudyOptions& options, const StudyContext& context) {
  options.Validate();
  const int held_out =
      options.held_out_operator < 0 ? options.stack.MakeWorld()->sizes().num_operators - 1 : options.held_out_operator;
  StackKernelStudy out = RepeatOverSeeds<StackKernelRun>(options.seeds, SeedScope::kPipeline, context.ranks,
                                                         [&](uint64_t seed) {
    StackKernelRun run;
    // (a), (b): f of every operator's train episodes, on the test episodes.
    const StudyWorld all = MakeStudyWorld(options.stack, seed, {.f = true, .f_without_operator = -1}, context);
    KernelReadoutOptions readouts = options.readouts;
    readouts.interventions.seed = seed;
    readouts.spread.seed = seed;
    run.stack = KernelReadouts(*all.f, all.split.test.Flatten(), readouts);
    const StudyWorld arm7 = MakeStudyWorld(options.arm7, seed, {.f = true}, context);
    run.arm7_spread = inference::MeasurePredictiveSpread(*arm7.f, arm7.split.test.Flatten(), readouts.spread);

    // (c): f* without the held-out operator, adapted to it with N of its transitions.
    const StudyWorld w = MakeStudyWorld(options.stack, seed, {.f = true, .f_without_operator = held_out}, context);
    const int64_t total = static_cast<int64_t>(options.regimes.size() * options.budgets.size());
    int64_t done = 0;
    for (const int n : options.budgets) {
      const models::AdaptationSets sets = models::MakeAdaptationSets(w.data, held_out, n, seed);
      for (const models::AdaptationRegime regime : options.regimes) {
        models::AdaptationOptions adaptation = options.adaptation;
        adaptation.regime = regime;
        adaptation.train.seed = seed;
        const models::AdaptationResult r = models::Adapt(*w.f, sets.shots, sets.heldout, adaptation);
        const std::string name = models::ToString(regime), key = std::to_string(n);
        run.one_step_mse[name][key] = r.heldout_mse;
        run.rollout_mse[name][key] =
            models::InterfaceRolloutMse(r.dynamics, r.interface, sets.heldout, options.rollout_horizon);
        context.Progress("adapt", ++done, total);
      }
    }
    return run;
  });
  out.report["budgets"] = options.budgets;
  out.report["held_out_operator"] = held_out;
  StampReport(out.report, "stack_kernel", context.command.empty() ? "stack_kernel" : context.command, options.ToJson());
  return out;
}

worlds::Controller InterfaceController(const models::RegressionNetwork& g) {
  return [&g](const Eigen::VectorXd& z, const Eigen::VectorXd& u) {
    Eigen::VectorXd x(z.size() + u.size()), a(g.output_dim());
    x << z, u;
    g.Predict(x.data(), a.data());
    return a;
  };
}

std::vector<Episode> RunClosedLoop(const worlds::ClosedLoop& loop, const ControllerFactory& controller, int episodes,
                                   int64_t first_id) {
  hpn::internal::CheckPositive("RunClosedLoop", "episodes", episodes);
  std::vector<Episode> runs(episodes);
  tbb::parallel_for(0, episodes, [&](int i) {
    const int64_t id = first_id + i;
    runs[i] = loop.RunEpisode(id, i % loop.num_tasks(), controller(id));
  });
  return runs;
}

const char* ClosedLoopVariant(bool corrupt_ax2) { return corrupt_ax2 ? "ax2" : "clean"; }

ClosedLoopEvaluation EvaluateClosedLoop(const worlds::ClosedLoop& loop, const ControllerFactory& controller,
                                        int episodes, int64_t first_id) {
  const std::vector<Episode> runs = RunClosedLoop(loop, controller, episodes, first_id);
  ClosedLoopEvaluation out;
  out.episodes = episodes;
  for (const Episode& e : runs) {
    out.successes += *e.success ? 1 : 0;
    out.records.push_back({e.episode_id, e.task_id, *e.success, loop.PhaseName(e.phases.back())});
  }
  out.success_rate = static_cast<double>(out.successes) / episodes;
  return out;
}

models::AdaptationOptions ClosedLoopAdaptationOptions::DefaultAdaptation() {
  models::AdaptationOptions a;
  a.interface_hidden = {64, 64};
  return a;
}

void ClosedLoopAdaptationOptions::Validate(const char* who) const {
  stack.Validate();
  CheckSeeds(seeds);
  hpn::internal::CheckPositive(who, "demonstrations", demonstrations);
  hpn::internal::CheckPositive(who, "evaluation_episodes", evaluation_episodes);
  hpn::internal::CheckPositive(who, "adaptation_steps", adaptation_steps);
}

nlohmann::json ClosedLoopAdaptationOptions::ToJson() const {
  nlohmann::json adapt = adaptation.ToJson();
  adapt["train"].erase("seed");
  adapt["train"].erase("epochs");  // set from adaptation_steps
  return {{"stack", stack.ToJson()},
          {"demonstrations", demonstrations},
          {"demonstrations_count", "episodes"},
          {"evaluation_episodes", evaluation_episodes},
          {"adaptation", adapt},
          {"adaptation_steps", adaptation_steps}};
}

void StackClosedLoopStudyOptions::Validate() const {
  constexpr const char* kFunction = "StackClosedLoopStudyOptions";
  ClosedLoopAdaptationOptions::Validate(kFunction);
  if (regimes.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "regimes", "is empty.");
  if (corrupt_ax2.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "corrupt_ax2", "is empty: name a variant.");
}

nlohmann::json StackClosedLoopStudyOptions::ToJson() const {
  std::vector<std::string> names, variants;
  for (models::AdaptationRegime r : regimes) names.push_back(models::ToString(r));
  for (bool c : corrupt_ax2) variants.push_back(ClosedLoopVariant(c));
  nlohmann::json j = ClosedLoopAdaptationOptions::ToJson();
  j["regimes"] = names;
  j["variants"] = variants;
  return j;
}

StackClosedLoopStudy RunStackClosedLoopStudy(const StackClosedLoopStudyOptions& options, const StudyContext& context) {
  options.Validate();
  const int64_t total = static_cast<int64_t>(options.corrupt_ax2.size() * options.regimes.size() + 1);
  StackClosedLoopStudy out = RepeatOverSeeds<StackClosedLoopRun>(options.seeds, SeedScope::kPipeline, context.ranks,
                                                                 [&](uint64_t seed) {
    const StudyWorld w = MakeStudyWorld(options.stack, seed, {.f = true, .f_without_operator = -1}, context);
    const std::unique_ptr<worlds::ClosedLoop> loop = ClosedLoopOf(*w.world, seed, "RunStackClosedLoopStudy");
    const Dataset demos = loop->Demonstrations(options.demonstrations, kStackDemonstrationIds);
    const TransitionTable clean = demos.Flatten();
    const TransitionTable heldout = w.split.test.Flatten();
    StackClosedLoopRun run;
    int64_t done = 0;
    // The ceiling: each evaluation episode run by a scripted operator (round robin).
    const int k = loop->num_operators();
    run.ceiling = EvaluateClosedLoop(
        *loop, [&](int64_t id) { return loop->Scripted(static_cast<int>(id % k), DeriveSeed(seed, id)); },
        options.evaluation_episodes, kStackEvaluationIds);
    context.Progress("closed loop", ++done, total);
    // Every (variant, regime) cell is an independent fit and evaluation, run in parallel.
    struct Cell {
      bool corrupt;
      models::AdaptationRegime regime;
      ClosedLoopRegime result;
    };
    std::vector<Cell> cells;
    for (const bool corrupt : options.corrupt_ax2) {
      for (const models::AdaptationRegime regime : options.regimes) cells.push_back({corrupt, regime, {}});
    }
    TransitionTable corrupted = clean;
    corrupted.actions *= 2.0;  // the recorded action is twice the one applied
    std::mutex progress;
    tbb::parallel_for(size_t{0}, cells.size(), [&](size_t c) {
      Cell& cell = cells[c];
      models::AdaptationOptions adaptation = options.adaptation;
      adaptation.regime = cell.regime;
      adaptation.train.seed = seed;
      adaptation.train.epochs = EpochsForSteps(options.adaptation_steps, clean.size(), adaptation.train.batch_size);
      adaptation.train.progress = nullptr;
      const models::AdaptationResult r = models::Adapt(*w.f, cell.corrupt ? corrupted : clean, heldout, adaptation);
      static_cast<ClosedLoopEvaluation&>(cell.result) = EvaluateClosedLoop(
          *loop, [&](int64_t) { return InterfaceController(r.interface); }, options.evaluation_episodes,
          kStackEvaluationIds);
      cell.result.heldout_mse = r.heldout_mse;
      const std::lock_guard<std::mutex> lock(progress);
      context.Progress("closed loop", ++done, total);
    });
    for (Cell& cell : cells) run.regimes[ClosedLoopVariant(cell.corrupt)][models::ToString(cell.regime)] = std::move(cell.result);
    for (const bool corrupt : options.corrupt_ax2) {
      const std::map<std::string, ClosedLoopRegime>& v = run.regimes[ClosedLoopVariant(corrupt)];
      const std::string freeze = models::ToString(models::AdaptationRegime::kFreeze),
                        scratch = models::ToString(models::AdaptationRegime::kScratch);
      if (v.contains(freeze) && v.contains(scratch)) {
        if (!run.freeze_beats_scratch) run.freeze_beats_scratch.emplace();
        (*run.freeze_beats_scratch)[ClosedLoopVariant(corrupt)] =
            v.at(freeze).success_rate > v.at(scratch).success_rate ? 1 : 0;
      }
    }
    return run;
  });
  nlohmann::json& report = out.report;
  // Per-episode records stay in per_seed; the top level holds the figures.
  auto strip = [](nlohmann::json& node) {
    if (!node.is_object()) return;
    if (node.contains("ceiling")) node["ceiling"].erase("records");
    if (node.contains("regimes")) {
      for (auto& variant : node["regimes"]) {
        for (auto& regime : variant) regime.erase("records");
      }
    }
  };
  strip(report);
  strip(report["std"]);
  // How many seeds freeze + g won: the sum of the per-seed wins.
  if (report.contains("freeze_beats_scratch")) {
    for (auto& [variant, value] : report["freeze_beats_scratch"].items()) {
      int64_t wins = 0;
      for (const StackClosedLoopRun& run : out.runs) wins += run.freeze_beats_scratch->at(variant);
      value = wins;
    }
    report["std"].erase("freeze_beats_scratch");
  }
  StampReport(report, "stack_closed_loop", context.command.empty() ? "stack_closed_loop" : context.command,
              options.ToJson());
  return out;
}

}  // namespace hpn::studies
