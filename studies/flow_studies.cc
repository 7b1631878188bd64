#include "hpn/studies/flow_studies.h"

#include "hpn/split.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

namespace {

std::function<void(int, int, double)> Iterations(const StudyContext& context, const char* task) {
  return [&context, task](int iteration, int iterations, double) { context.Progress(task, iteration, iterations); };
}

}  // namespace

FlowToyStudy FlowToyOverSeeds(studies::FlowToyOptions options, const std::vector<uint64_t>& seeds,
                              const StudyContext& context) {
  FlowToyStudy out;
  options.training.progress = Iterations(context, "flow toy");
  static_cast<SeededRuns<FlowToyFigures>&>(out) =
      RepeatOverSeeds<FlowToyFigures>(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
        options.training.seed = seed;
        FlowToyResult result = RunFlowToy(options);
        FlowToyFigures figures = FlowToyFigures::Of(result);
        if (!out.first) out.first = std::move(result);
        return figures;
      });
  options.training.progress = nullptr;
  nlohmann::json config = options.ToJson();
  config["training"].erase("seed");
  StampReport(out.report, "flow_toy", context.command, config);
  return out;
}

SeededRuns<FlowPhysicsRun> FlowPhysicsOverSeeds(const Dataset& data, models::PhysicsFlowOptions options,
                                                double test_fraction, const std::vector<uint64_t>& seeds,
                                                const StudyContext& context) {
  options.training.progress = Iterations(context, "train physics flow");
  SeededRuns<FlowPhysicsRun> out =
      RepeatOverSeeds<FlowPhysicsRun>(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
        const DatasetSplit split = Split(data, SplitAxis::kEpisode, test_fraction, seed);
        options.training.seed = seed;
        const models::FlowModel flow = models::FitPhysicsFlow(split.train.Flatten(), options);
        const models::CfmShuffle shuffle =
            models::CfmShuffleRatio(flow, split.test.Flatten(), options.training.sigma, seed);
        return FlowPhysicsRun{shuffle.loss_true, shuffle.loss_shuffled, shuffle.ratio};
      });
  options.training.progress = nullptr;
  nlohmann::json config = options.ToJson();
  config["training"].erase("seed");
  config["test_fraction"] = test_fraction;
  StampReport(out.report, "flow_physics", context.command, config);
  return out;
}

const FlowAdaptationResult& FlowAdaptationRun::At(int budget, models::AdaptationRegime regime) const {
  return shots.at(std::to_string(budget)).at(models::ToString(regime));
}

SeededRuns<FlowAdaptationRun> FlowAdaptationOverSeeds(const Dataset& data, int operator_id,
                                                      const std::vector<int>& budgets,
                                                      models::PhysicsFlowOptions physics,
                                                      FlowAdaptationOptions adaptation,
                                                      const std::vector<uint64_t>& seeds,
                                                      const StudyContext& context) {
  adaptation.path_sigma = physics.training.sigma;  // g sees the path the frozen flow was trained on
  adaptation.Validate();
  // Every budget against the data before any training: a budget beyond the operator's
  // shots fails in a second, not after the physics flow is trained.
  for (uint64_t seed : seeds) {
    for (int n : budgets) models::MakeAdaptationSets(data, operator_id, n, seed);
  }
  const TransitionTable others =
      Filter(data, [operator_id](const Episode& e) { return e.operator_id != operator_id; }).Flatten();
  physics.training.progress = Iterations(context, "train physics flow");
  const std::vector<models::AdaptationRegime> regimes = {models::AdaptationRegime::kFreeze,
                                                         models::AdaptationRegime::kScratch};
  SeededRuns<FlowAdaptationRun> out =
      RepeatOverSeeds<FlowAdaptationRun>(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
        physics.training.seed = seed;
        const models::FlowModel flow = models::FitPhysicsFlow(others, physics);
        FlowAdaptationRun run;
        int64_t done = 0;
        for (size_t b = 0; b < budgets.size(); ++b) {
          const models::AdaptationSets sets = models::MakeAdaptationSets(data, operator_id, budgets[b], seed);
          if (b == 0) run.true_actions = ScoreWithTrueActions(flow, sets.heldout, adaptation);
          for (models::AdaptationRegime regime : regimes) {
            FlowAdaptationOptions o = adaptation;
            o.regime = regime;
            o.seed = seed;
            run.shots[std::to_string(budgets[b])][models::ToString(regime)] =
                AdaptFlow(flow, sets.shots, sets.heldout, o);
            context.Progress("adapt", ++done, static_cast<int64_t>(budgets.size() * regimes.size()));
          }
        }
        return run;
      });
  physics.training.progress = nullptr;
  nlohmann::json config = {{"operator", operator_id}, {"shots", budgets}, {"physics_flow", physics.ToJson()},
                           {"adaptation", adaptation.ToJson()}};
  config["physics_flow"]["training"].erase("seed");
  StampReport(out.report, "flow_adapt", context.command, config);
  return out;
}

}  // namespace hpn::studies
