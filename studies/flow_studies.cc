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
  out.report = RepeatOverSeeds(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
    options.training.seed = seed;
    studies::FlowToyResult result = studies::RunFlowToy(options);
    nlohmann::json record = result.ToJson();
    if (!out.first) out.first = std::move(result);
    return record;
  });
  options.training.progress = nullptr;
  nlohmann::json config = options.ToJson();
  config["training"].erase("seed");
  StampReport(out.report, "flow_toy", context.command, config);
  return out;
}

nlohmann::json FlowPhysicsOverSeeds(const Dataset& data, models::PhysicsFlowOptions options, double test_fraction,
                                    const std::vector<uint64_t>& seeds, const StudyContext& context) {
  options.training.progress = Iterations(context, "train physics flow");
  nlohmann::json report = RepeatOverSeeds(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
    const DatasetSplit split = Split(data, SplitAxis::kEpisode, test_fraction, seed);
    options.training.seed = seed;
    const models::FlowModel flow = models::FitPhysicsFlow(split.train.Flatten(), options);
    const models::CfmShuffle shuffle = models::CfmShuffleRatio(flow, split.test.Flatten(), options.training.sigma, seed);
    return nlohmann::json{{"cfm_loss", {{"true", shuffle.loss_true}, {"shuffled", shuffle.loss_shuffled}}},
                          {"ratios", {{"cfm_shuffle", shuffle.ratio}}}};
  });
  options.training.progress = nullptr;
  nlohmann::json config = options.ToJson();
  config["training"].erase("seed");
  config["test_fraction"] = test_fraction;
  StampReport(report, "flow_physics", context.command, config);
  return report;
}

nlohmann::json FlowAdaptationOverSeeds(const Dataset& data, int operator_id, const std::vector<int>& budgets,
                                       models::PhysicsFlowOptions physics, studies::FlowAdaptationOptions adaptation,
                                       const std::vector<uint64_t>& seeds, const StudyContext& context) {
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
  nlohmann::json report = RepeatOverSeeds(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
    physics.training.seed = seed;
    const models::FlowModel flow = models::FitPhysicsFlow(others, physics);
    nlohmann::json record;
    int64_t done = 0;
    for (int n : budgets) {
      const models::AdaptationSets sets = models::MakeAdaptationSets(data, operator_id, n, seed);
      if (!record.contains("true_actions")) {
        record["true_actions"] = studies::ScoreWithTrueActions(flow, sets.heldout, adaptation).ToJson();
      }
      for (models::AdaptationRegime regime : regimes) {
        studies::FlowAdaptationOptions o = adaptation;
        o.regime = regime;
        o.seed = seed;
        record["shots"][std::to_string(n)][models::ToString(regime)] =
            studies::AdaptFlow(flow, sets.shots, sets.heldout, o).ToJson();
        context.Progress("adapt", ++done, static_cast<int64_t>(budgets.size() * regimes.size()));
      }
    }
    return record;
  });
  physics.training.progress = nullptr;
  nlohmann::json config = {{"operator", operator_id}, {"shots", budgets}, {"physics_flow", physics.ToJson()},
                           {"adaptation", adaptation.ToJson()}};
  config["physics_flow"]["training"].erase("seed");
  StampReport(report, "flow_adapt", context.command, config);
  return report;
}

}  // namespace hpn::studies
