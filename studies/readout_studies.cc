#include "hpn/studies/readout_studies.h"

#include "hpn/inference/fingerprint.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

InterventionsStudy InterventionsOverSeeds(inference::DynamicsView dynamics, const TransitionTable& data,
                                          inference::InterventionOptions options, const std::vector<uint64_t>& seeds,
                                          const StudyContext& context) {
  InterventionsStudy out;
  static_cast<SeededRuns<inference::InterventionFigures>&>(out) = RepeatOverSeeds<inference::InterventionFigures>(
      seeds, SeedScope::kDraws, context.ranks, [&](uint64_t seed) {
        options.seed = seed;
        inference::InterventionReport r = inference::RunInterventions(dynamics, data, options);
        inference::InterventionFigures figures = inference::InterventionFigures::Of(r);
        if (!out.first) out.first = std::move(r);
        return figures;
      });
  StampReport(out.report, "intervene", context.command, {{"mix_alternatives", options.mix_alternatives}});
  return out;
}

SeededRuns<inference::PredictiveSpread> PredictiveSpreadOverSeeds(inference::DynamicsView dynamics,
                                                                  const TransitionTable& data,
                                                                  inference::PredictiveSpreadOptions options,
                                                                  const std::vector<uint64_t>& seeds) {
  SeededRuns<inference::PredictiveSpread> out = RepeatOverSeeds<inference::PredictiveSpread>(
      seeds, SeedScope::kDraws, nullptr, [&](uint64_t seed) {
        options.seed = seed;
        return inference::MeasurePredictiveSpread(dynamics, data, options);
      });
  out.report.erase("per_seed");
  out.report["config"] = options.ToJson();
  out.report["config"].erase("seed");
  return out;
}

SeededRuns<inference::MultistepFigures> MultistepOverSeeds(inference::DynamicsView dynamics, const Dataset& data,
                                                          inference::MultistepOptions options,
                                                          const std::vector<uint64_t>& seeds,
                                                          const StudyContext& context) {
  SeededRuns<inference::MultistepFigures> out = RepeatOverSeeds<inference::MultistepFigures>(
      seeds, SeedScope::kDraws, context.ranks, [&](uint64_t seed) {
        options.seed = seed;
        return inference::MultistepFigures::Of(inference::MultistepRatios(dynamics, data, options));
      });
  StampReport(out.report, "multistep", context.command,
              {{"horizons", options.horizons}, {"windows", options.max_windows}});
  return out;
}

SeededRuns<models::LouoFigures> LouoOverSeeds(const Dataset& data, models::LouoOptions options,
                                              const std::vector<uint64_t>& seeds, const StudyContext& context) {
  const int operators = options.operators.empty() ? data.metadata.num_operators()
                                                  : static_cast<int>(options.operators.size());
  const int64_t total = 3 * static_cast<int64_t>(operators) * static_cast<int64_t>(seeds.size());
  int64_t finished = 0;
  SeededRuns<models::LouoFigures> out =
      RepeatOverSeeds<models::LouoFigures>(seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
        options.seed = seed;
        options.progress = [&](int done, int) { context.Progress("louo", finished + done, total); };
        models::LouoFigures record = models::LouoFigures::Of(models::LeaveOneUserOut(data, options));
        finished += 3 * operators;
        return record;
      });
  options.progress = nullptr;
  nlohmann::json config = options.ToJson();
  config.erase("seed");
  StampReport(out.report, "louo", context.command, config);
  return out;
}

SeededRuns<inference::FingerprintResult> FingerprintOverSeeds(inference::HabitsView pooled, const Dataset& data,
                                                              const std::vector<uint64_t>& seeds,
                                                              const StudyContext& context) {
  SeededRuns<inference::FingerprintResult> out = RepeatOverSeeds<inference::FingerprintResult>(
      seeds, SeedScope::kDraws, context.ranks,
      [&](uint64_t seed) { return inference::OperatorFingerprint(pooled, data, seed); });
  StampReport(out.report, "fingerprint", context.command,
              {{"classifier", "nearest centroid, leave one episode out"}, {"policy", "pooled prior (kAnyOperator)"}});
  return out;
}

}  // namespace hpn::studies
