#include "hpn/studies/stack_studies.h"

#include <algorithm>
#include <mutex>
#include <string>

#include <tbb/parallel_for.h>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

namespace {

const char* Variant(bool corrupt_ax2) { return corrupt_ax2 ? "ax2" : "clean"; }

template <typename Training>
nlohmann::json TrainingJson(const Training& training) {
  nlohmann::json j = training.ToJson();
  j.erase("seed");
  return j;
}

}  // namespace

int EpochsForSteps(int64_t steps, int64_t transitions, int batch_size) {
  hpn::internal::CheckPositive("EpochsForSteps", "transitions", transitions);
  hpn::internal::CheckPositive("EpochsForSteps", "batch_size", batch_size);
  const int64_t batches = (transitions + batch_size - 1) / batch_size;
  return static_cast<int>(std::max<int64_t>(1, (steps + batches - 1) / batches));
}

StackStudyOptions StackStudyOptions::Default() { return {}; }

StackStudyOptions StackStudyOptions::Quick() {
  StackStudyOptions o;
  o.world = models::StackOptions::Small();
  o.f_spec.hidden = {64, 64};
  o.f_training.train.epochs = 15;
  return o;
}

void StackStudyOptions::Validate() const {
  world.Validate();
  hpn::internal::CheckInRange("StackStudyOptions", "test_fraction", test_fraction, 0.0, 0.9);
  f_training.train.Validate();
}

nlohmann::json StackStudyOptions::ToJson() const {
  return {{"world", "stack"},
          {"operators", world.num_operators},
          {"tasks", world.num_tasks},
          {"episodes_per_operator_task", world.episodes_per_operator_task},
          {"steps_per_episode", world.steps_per_episode},
          {"command_level", models::ToString(world.command_level)},
          {"torque_noise", world.physics.torque_noise},
          {"split", {{"axis", "episode"}, {"test_fraction", test_fraction}}},
          {"f", {{"kind", models::ToString(f_spec.kind)}, {"hidden", f_spec.hidden},
                 {"activation", models::ToString(f_spec.activation)}, {"training", TrainingJson(f_training)}}}};
}

StackStudyWorld MakeStackStudyWorld(const StackStudyOptions& options, uint64_t seed, int held_out,
                                    const StudyContext& context) {
  options.Validate();
  StackStudyWorld w;
  w.seed = seed;
  w.world = models::MakeStackWorld(options.world, seed);
  context.Progress("generate", 0, 1);
  w.data = models::GenerateStack(w.world);
  context.Progress("generate", 1, 1);
  w.split = Split(w.data, SplitAxis::kEpisode, options.test_fraction, seed);
  w.config = options.ToJson();
  w.config["seed"] = seed;
  w.config["transitions"] = w.data.num_transitions();
  w.config["held_out_operator"] = held_out;
  models::DynamicsTraining training = options.f_training;
  training.train.seed = seed;
  training.train.progress = [&context](const models::TrainProgress& p) { context.Progress("train f", p.epoch, p.num_epochs); };
  const Dataset train =
      held_out < 0 ? w.split.train : Filter(w.split.train, [held_out](const Episode& e) { return e.operator_id != held_out; });
  w.f = models::FitDynamicsModel(train, options.f_spec, training).model;
  return w;
}

nlohmann::json KernelReadoutOptions::ToJson() const {
  return {{"mix_alternatives", interventions.mix_alternatives}, {"predictive_spread", spread.ToJson()}};
}

nlohmann::json KernelReadouts(inference::DynamicsView f, const TransitionTable& test, const KernelReadoutOptions& options) {
  const inference::InterventionRatio mix =
      inference::MixRatio(f, test, options.interventions.mix_alternatives, options.interventions.seed);
  const inference::InterventionRatio shuffle = inference::ShuffleRatio(f, test, options.interventions.seed);
  return {{"mse_true", shuffle.mse_true},
          {"ratios", {{"mix", mix.ratio}, {"shuffle", shuffle.ratio}}},
          {"predictive_spread", inference::MeasurePredictiveSpread(f, test, options.spread).ToJson()}};
}

void StackKernelStudyOptions::Validate() const {
  constexpr const char* kFunction = "StackKernelStudyOptions";
  stack.Validate();
  arm7.Validate();
  CheckSeeds(seeds);
  if (held_out_operator >= stack.world.num_operators) {
    hpn::internal::ThrowInvalidArgument(kFunction, "held_out_operator",
                                        "is " + std::to_string(held_out_operator) + ", but the world has " +
                                            std::to_string(stack.world.num_operators) + " operators.");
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
          {"held_out_operator", held_out_operator < 0 ? stack.world.num_operators - 1 : held_out_operator},
          {"budgets", budgets},
          {"regimes", names},
          {"adaptation", adaptation.ToJson()},
          {"rollout_horizon", rollout_horizon},
          {"readouts", readouts.ToJson()}};
}

nlohmann::json RunStackKernelStudy(const StackKernelStudyOptions& options, const StudyContext& context) {
  options.Validate();
  const int held_out = options.held_out_operator < 0 ? options.stack.world.num_operators - 1 : options.held_out_operator;
  nlohmann::json report = RepeatOverSeeds(options.seeds, SeedScope::kPipeline, context.ranks, [&](uint64_t seed) {
    nlohmann::json run;
    // (a), (b): f of every operator's train episodes, on the test episodes.
    const StackStudyWorld all = MakeStackStudyWorld(options.stack, seed, -1, context);
    KernelReadoutOptions readouts = options.readouts;
    readouts.interventions.seed = seed;
    readouts.spread.seed = seed;
    run["stack"] = KernelReadouts(all.f, all.split.test.Flatten(), readouts);
    const StudyWorld arm7 = MakeStudyWorld(options.arm7, seed, {.f = true}, context);
    run["arm7"]["predictive_spread"] =
        inference::MeasurePredictiveSpread(*arm7.f, arm7.split.test.Flatten(), readouts.spread).ToJson();

    // (c): f* without the held-out operator, adapted to it with N of its transitions.
    const StackStudyWorld w = MakeStackStudyWorld(options.stack, seed, held_out, context);
    const int64_t total = static_cast<int64_t>(options.regimes.size() * options.budgets.size());
    int64_t done = 0;
    for (const int n : options.budgets) {
      const models::AdaptationSets sets = models::MakeAdaptationSets(w.data, held_out, n, seed);
      for (const models::AdaptationRegime regime : options.regimes) {
        models::AdaptationOptions adaptation = options.adaptation;
        adaptation.regime = regime;
        adaptation.train.seed = seed;
        const models::AdaptationResult r = models::Adapt(w.f, sets.shots, sets.heldout, adaptation);
        const std::string name = models::ToString(regime), key = std::to_string(n);
        run["one_step_mse"][name][key] = r.heldout_mse;
        run["rollout_mse"][name][key] =
            models::InterfaceRolloutMse(r.dynamics, r.interface, sets.heldout, options.rollout_horizon);
        context.Progress("adapt", ++done, total);
      }
    }
    return run;
  });
  report["budgets"] = options.budgets;
  report["held_out_operator"] = held_out;
  nlohmann::json config = options.ToJson();
  StampReport(report, "stack_kernel", context.command.empty() ? "stack_kernel" : context.command, config);
  return report;
}

models::StackController InterfaceController(const models::RegressionNetwork& g) {
  return [&g](const Eigen::VectorXd& z, const Eigen::VectorXd& u) {
    Eigen::VectorXd x(z.size() + u.size()), a(g.output_dim());
    x << z, u;
    g.Predict(x.data(), a.data());
    return a;
  };
}

std::vector<Episode> RunClosedLoop(const models::StackWorld& world, const StackControllerFactory& controller,
                                   int episodes, int64_t first_id) {
  hpn::internal::CheckPositive("RunClosedLoop", "episodes", episodes);
  std::vector<Episode> runs(episodes);
  tbb::parallel_for(0, episodes, [&](int i) {
    const int64_t id = first_id + i;
    runs[i] = models::ClosedLoopEpisode(world, id, i % world.options.num_tasks, controller(id));
  });
  return runs;
}

nlohmann::json EvaluateClosedLoop(const models::StackWorld& world, const StackControllerFactory& controller, int episodes,
                                  int64_t first_id) {
  const std::vector<Episode> runs = RunClosedLoop(world, controller, episodes, first_id);
  nlohmann::json records = nlohmann::json::array();
  int64_t successes = 0;
  for (const Episode& e : runs) {
    successes += *e.success ? 1 : 0;
    records.push_back({{"episode_id", e.episode_id},
                       {"task_id", e.task_id},
                       {"success", *e.success},
                       {"final_phase", models::ToString(static_cast<models::StackPhase>(e.phases.back()))}});
  }
  return {{"success_rate", static_cast<double>(successes) / episodes},
          {"successes", successes},
          {"episodes", episodes},
          {"records", records}};
}

models::AdaptationOptions StackClosedLoopStudyOptions::DefaultAdaptation() {
  models::AdaptationOptions a;
  a.interface_hidden = {64, 64};
  return a;
}

void StackClosedLoopStudyOptions::Validate() const {
  constexpr const char* kFunction = "StackClosedLoopStudyOptions";
  stack.Validate();
  CheckSeeds(seeds);
  hpn::internal::CheckPositive(kFunction, "demonstrations", demonstrations);
  hpn::internal::CheckPositive(kFunction, "evaluation_episodes", evaluation_episodes);
  hpn::internal::CheckPositive(kFunction, "adaptation_steps", adaptation_steps);
  if (regimes.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "regimes", "is empty.");
  if (corrupt_ax2.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "corrupt_ax2", "is empty: name a variant.");
}

nlohmann::json StackClosedLoopStudyOptions::ToJson() const {
  std::vector<std::string> names, variants;
  for (models::AdaptationRegime r : regimes) names.push_back(models::ToString(r));
  for (bool c : corrupt_ax2) variants.push_back(Variant(c));
  nlohmann::json adapt = adaptation.ToJson();
  adapt["train"].erase("seed");
  adapt["train"].erase("epochs");  // set from adaptation_steps
  return {{"stack", stack.ToJson()},
          {"demonstrations", demonstrations},
          {"demonstrations_count", "episodes"},
          {"evaluation_episodes", evaluation_episodes},
          {"regimes", names},
          {"variants", variants},
          {"adaptation", adapt},
          {"adaptation_steps", adaptation_steps}};
}

nlohmann::json RunStackClosedLoopStudy(const StackClosedLoopStudyOptions& options, const StudyContext& context) {
  options.Validate();
  const int64_t total = static_cast<int64_t>(options.corrupt_ax2.size() * options.regimes.size() + 1);
  nlohmann::json report = RepeatOverSeeds(options.seeds, SeedScope::kPipeline, context.ranks, [&](uint64_t seed) {
    const StackStudyWorld w = MakeStackStudyWorld(options.stack, seed, -1, context);
    const Dataset demos = models::GenerateStackEpisodes(w.world, options.demonstrations, kStackDemonstrationIds);
    const TransitionTable clean = demos.Flatten();
    const TransitionTable heldout = w.split.test.Flatten();
    nlohmann::json run;
    int64_t done = 0;
    // The ceiling: each evaluation episode run by a scripted operator (round robin).
    const int k = options.stack.world.num_operators;
    run["ceiling"] = EvaluateClosedLoop(
        w.world,
        [&](int64_t id) { return models::ScriptedStackController(w.world, static_cast<int>(id % k), DeriveSeed(seed, id)); },
        options.evaluation_episodes, kStackEvaluationIds);
    context.Progress("closed loop", ++done, total);
    // Every (variant, regime) cell is an independent fit and evaluation, run in parallel.
    struct Cell {
      bool corrupt;
      models::AdaptationRegime regime;
      nlohmann::json result;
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
      const models::AdaptationResult r = models::Adapt(w.f, cell.corrupt ? corrupted : clean, heldout, adaptation);
      cell.result = EvaluateClosedLoop(
          w.world, [&](int64_t) { return InterfaceController(r.interface); }, options.evaluation_episodes,
          kStackEvaluationIds);
      cell.result["heldout_mse"] = r.heldout_mse;
      const std::lock_guard<std::mutex> lock(progress);
      context.Progress("closed loop", ++done, total);
    });
    for (Cell& cell : cells) run["regimes"][Variant(cell.corrupt)][models::ToString(cell.regime)] = std::move(cell.result);
    for (const bool corrupt : options.corrupt_ax2) {
      const nlohmann::json& v = run["regimes"][Variant(corrupt)];
      if (v.contains("freeze") && v.contains("scratch")) {
        run["freeze_beats_scratch"][Variant(corrupt)] =
            v["freeze"]["success_rate"].get<double>() > v["scratch"]["success_rate"].get<double>() ? 1 : 0;
      }
    }
    return run;
  });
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
      for (const auto& record : report["per_seed"]) wins += record["freeze_beats_scratch"][variant].get<int64_t>();
      value = wins;
    }
    report["std"].erase("freeze_beats_scratch");
  }
  StampReport(report, "stack_closed_loop", context.command.empty() ? "stack_closed_loop" : context.command,
              options.ToJson());
  return report;
}

}  // namespace hpn::studies
