#include "hpn/studies/reverse_scoring_study.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "hpn/atomic_file.h"
#include "hpn/internal/check.h"
#include "hpn/inference/interventions.h"
#include "hpn/report.h"

namespace hpn::studies {

namespace {

// A per-trial figure for the CSV: empty where it is undefined (NaN), as CSV readers expect.
struct Blank {
  double x;
};
std::ostream& operator<<(std::ostream& out, Blank b) {
  if (std::isfinite(b.x)) out << b.x;
  return out;
}

// One seed's scoring figures with operator identification beside them.
nlohmann::json ScoringRecord(const inference::ReverseScoringResult& run,
                             const inference::OperatorIdentification& identification) {
  nlohmann::json record = run.ToJson();
  record["operator_id_top1"] = identification.top1;
  record["operator_id_chance"] = identification.chance;
  return record;
}

// The feasible generator's radius per state dimension, for the configuration: the mean
// over runs (they agree unless each run drew its own world).
nlohmann::json AmbiguityRadius(const std::vector<inference::ReverseScoringResult>& runs) {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(runs.front().ambiguity_radius.size());
  for (const inference::ReverseScoringResult& r : runs) mean += r.ambiguity_radius / static_cast<double>(runs.size());
  return std::vector<double>(mean.data(), mean.data() + mean.size());
}

// The calibration guard: a warning when the scored set's true transitions fall inside F
// less often than `threshold` (the lowest run's, where each run scored its own world).
std::vector<std::string> CalibrationWarnings(const std::vector<inference::ReverseScoringResult>& runs,
                                             double threshold) {
  double lowest = 1.0;
  for (const inference::ReverseScoringResult& r : runs) {
    if (std::isfinite(r.physics_calibration)) lowest = std::min(lowest, r.physics_calibration);
  }
  if (lowest >= threshold) return {};
  std::ostringstream text;
  text << std::setprecision(3) << "physics_calibration is " << lowest << ", below " << threshold
       << ": only that share of the scored set's true transitions lies inside f's feasible set, so f's noise model "
          "does not fit this data (another world, task or state range?) and the physics factor misleads every "
          "figure; train f on data that covers these states, or refit its noise on them";
  return {text.str()};
}

// What every reverse-scoring report adds after the seeds' aggregation: the calibration
// guard, the intervals, operator identification's counts over the distinct
// identifications, the radius; the warnings and intervals are returned typed.
struct ScoringSummary {
  ScoringIntervalSet intervals;
  std::vector<std::string> warnings;
};
ScoringSummary AddScoringSummary(nlohmann::json& report, nlohmann::json& config,
                                 const std::vector<inference::ReverseScoringResult>& runs,
                                 const std::vector<inference::OperatorIdentification>& identifications,
                                 SeedScope scope, const IntervalOptions& intervals, double calibration_threshold) {
  ScoringSummary out{ScoringIntervals(runs, identifications, scope == SeedScope::kCandidates, intervals),
                     CalibrationWarnings(runs, calibration_threshold)};
  for (const std::string& w : out.warnings) report["warnings"].push_back(w);
  report["intervals"] = out.intervals.ToJson();
  // The identifications' counts pooled (one when every run scored the same episodes).
  report["operator_identification"] = inference::PoolIdentifications(identifications).ToJson();
  config["ambiguity_radius"] = AmbiguityRadius(runs);
  config["intervals"] = intervals.ToJson();
  return out;
}

// The typed runs of results scored with `options` over `seeds`.
ScoringRuns TypedRuns(std::vector<inference::ReverseScoringResult> results,
                      const std::vector<inference::OperatorIdentification>& identifications,
                      const std::vector<uint64_t>& seeds, const inference::ReverseScoringOptions& options,
                      SeedScope scope, ScoringSummary summary) {
  ScoringRuns out;
  out.seeds = seeds;
  for (size_t i = 0; i < results.size(); ++i) {
    out.runs.push_back({std::move(results[i]), identifications[identifications.size() == 1 ? 0 : i]});
  }
  out.options = options;
  // What the options point to is the caller's, and may not outlive this result.
  out.options.progress = nullptr;
  out.options.physics = nullptr;
  out.options.state_prior = nullptr;
  out.options.ranks = nullptr;
  out.scope = scope;
  out.intervals = std::move(summary.intervals);
  out.warnings = std::move(summary.warnings);
  return out;
}

// One world scored once with `scoring` at `seed`: the run and the world's operator
// identification (computed once per world by the caller) are appended, the seed's record
// returned.
nlohmann::json ScoreWorld(const StudyWorld& w, inference::ReverseScoringOptions scoring, uint64_t seed,
                          const inference::OperatorIdentification& identification,
                          std::vector<inference::ReverseScoringResult>& runs,
                          std::vector<inference::OperatorIdentification>& identifications) {
  scoring.seed = seed;
  runs.push_back(inference::ScoreReverse(*w.f, *w.habits, *w.pooled, w.split.test, scoring));
  identifications.push_back(identification);
  return ScoringRecord(runs.back(), identification);
}

}  // namespace

ScoringRuns ScoreOverSeeds(const ScoringModels& models, const Dataset& test, inference::ReverseScoringOptions options,
                           const std::vector<uint64_t>& seeds, const IntervalOptions& intervals,
                           const StudyContext& context) {
  return ScoreOverSeeds(models, MakeScoringCorpus(models.habits, test), std::move(options), seeds, intervals, context);
}

ScoringRuns ScoreOverSeeds(const ScoringModels& models, const ScoringCorpus& test,
                           inference::ReverseScoringOptions options, const std::vector<uint64_t>& seeds,
                           const IntervalOptions& intervals, const StudyContext& context) {
  CheckSeeds(seeds);
  intervals.Validate();
  std::vector<inference::ReverseScoringResult> results;
  const int64_t trials = std::min<int64_t>(options.num_trials, test.table.size());
  const int64_t total = trials * static_cast<int64_t>(seeds.size());
  const inference::OperatorIdentification& identification = test.identification;
  nlohmann::json report = RepeatOverSeeds(seeds, SeedScope::kCandidates, [&](uint64_t seed) {
    const int64_t done_before = static_cast<int64_t>(results.size()) * trials;
    options.seed = seed;
    options.progress = [&context, done_before, total](int64_t done, int64_t) {
      context.Progress("score", done_before + done, total);
    };
    results.push_back(
        inference::ScoreReverse(models.dynamics, models.habits, models.pooled, test.table, test.metadata, options));
    return ScoringRecord(results.back(), identification);
  });
  options.progress = nullptr;
  nlohmann::json config = options.ToJson();
  config.erase("seed");
  ScoringSummary summary = AddScoringSummary(report, config, results, {identification}, SeedScope::kCandidates,
                                             intervals, options.calibration_threshold);
  report["pool_bytes"] = test.table.Bytes();  // the candidate generators' pools: the test set's transitions
  StampReport(report, "score", context.command, config);
  ScoringRuns out =
      TypedRuns(std::move(results), {identification}, seeds, options, SeedScope::kCandidates, std::move(summary));
  out.report = std::move(report);
  return out;
}

void WriteTrialsCsv(const ScoringRuns& scoring, const std::string& path) {
  WriteTextFileAtomically(path, [&](std::ostream& out) {
    out << "seed,trial,transition,operator,task,true_index,mass_physics_only,mass_correct_habit,"
           "mass_wrong_habit,mass_pooled_habit,top1_physics_only,top1_correct_habit,"
           "top1_wrong_habit,wins,gt_feasible,solver_failures\n";
    for (size_t i = 0; i < scoring.runs.size(); ++i) {
      for (const inference::TrialRecord& r : scoring.runs[i].result.trials) {
        out << scoring.seeds[i] << ',' << r.trial << ',' << r.transition << ',' << r.operator_id << ',' << r.task_id
            << ',' << r.true_index << ',' << r.mass_physics_only << ',' << r.mass_correct_habit << ','
            << Blank(r.mass_wrong_habit) << ',' << Blank(r.mass_pooled_habit) << ',' << r.top1_physics_only << ','
            << r.top1_correct_habit << ',' << Blank(r.top1_wrong_habit) << ',' << r.wins
            << ',' << r.gt_feasible << ',' << r.solver_failures << '\n';
      }
    }
  });
}

nlohmann::json ReverseScoringStudyOptions::ToJson() const {
  nlohmann::json s = scoring.ToJson();
  s.erase("seed");
  return {{"world", world.ToJson()},
          {"scoring", s},
          {"scope", studies::ToString(scope)},
          {"world_seed", world_seed},
          {"intervals", intervals.ToJson()}};
}

ReverseScoringStudy RunReverseScoringStudy(const ReverseScoringStudyOptions& options, const StudyContext& context) {
  CheckSeeds(options.seeds);
  if (options.scope != SeedScope::kCandidates && options.scope != SeedScope::kPipeline) {
    hpn::internal::ThrowInvalidArgument("RunReverseScoringStudy", "scope",
                                        "must be candidates (one world) or pipeline (a world per seed).");
  }
  nlohmann::json config = options.ToJson();
  const StudyModels all{true, true, true};
  ReverseScoringStudy out;
  // The physics-facing readout of the world's f: the shuffle ratio on the test episodes.
  auto shuffle_record = [&out](const StudyWorld& w, uint64_t seed) {
    const inference::InterventionRatio r = inference::ShuffleRatio(*w.f, w.split.test.Flatten(), seed);
    out.shuffle.push_back(r);
    return nlohmann::json{{"ratios", {{"shuffle", r.ratio}}}, {"mse", {{"true", r.mse_true}, {"shuffle", r.mse_intervened}}}};
  };
  nlohmann::json report;
  if (options.scope == SeedScope::kCandidates) {
    out.world = MakeStudyWorld(options.world, options.world_seed, all, context);
    out.scoring = ScoreOverSeeds({*out.world.f, *out.world.habits, *out.world.pooled}, out.world.split.test,
                                 options.scoring, options.seeds, options.intervals, context);
    report = std::move(out.scoring.report);
    report.update(shuffle_record(out.world, options.world_seed));
    config["ambiguity_radius"] = report["config"]["ambiguity_radius"];
  } else {
    std::vector<inference::ReverseScoringResult> runs;
    std::vector<inference::OperatorIdentification> identifications;
    report = RepeatOverSeeds(options.seeds, SeedScope::kPipeline, [&](uint64_t seed) {
      StudyWorld w = MakeStudyWorld(options.world, seed, all, context);
      nlohmann::json record =
          ScoreWorld(w, options.scoring, seed, inference::IdentifyOperators(*w.habits, w.split.test), runs, identifications);
      record.update(shuffle_record(w, seed));
      context.Progress("pipeline seeds", static_cast<int64_t>(runs.size()), static_cast<int64_t>(options.seeds.size()));
      if (runs.size() == 1) out.world = std::move(w);
      return record;
    });
    ScoringSummary summary = AddScoringSummary(report, config, runs, identifications, SeedScope::kPipeline,
                                               options.intervals, options.scoring.calibration_threshold);
    out.scoring = TypedRuns(std::move(runs), identifications, options.seeds, options.scoring, SeedScope::kPipeline,
                            std::move(summary));
  }
  report["world"] = nlohmann::json::parse(out.world.data.metadata.world_config_json);
  report["dataset"] = SummarizeDataset(out.world.data);
  StampReport(report, "reverse_scoring", context.command, config);
  out.scoring.report = std::move(report);
  return out;
}

void AmbiguitySweepOptions::Validate() const {
  CheckSeeds(study.seeds);
  study.world.Validate();
  study.scoring.Validate();
  study.intervals.Validate();
  if (scales.empty()) hpn::internal::ThrowInvalidArgument("AmbiguitySweepOptions", "scales", "is empty.");
  for (double scale : scales) hpn::internal::CheckNonNegative("AmbiguitySweepOptions", "scales", scale);
}

nlohmann::json AmbiguitySweepOptions::ToJson() const {
  nlohmann::json j = study.ToJson();
  j.erase("scope");
  j.erase("world_seed");
  j["scales"] = scales;
  j["neighbours"] = neighbours;
  return j;
}

namespace {

// The generators with `neighbours` in place of `feasible` (appended when there is none).
std::vector<inference::CandidateGenerator> WithNeighbours(std::vector<inference::CandidateGenerator> generators) {
  using inference::CandidateGenerator;
  const auto it = std::find(generators.begin(), generators.end(), CandidateGenerator::kFeasible);
  if (it != generators.end()) {
    *it = CandidateGenerator::kNeighbours;
  } else {
    generators.push_back(CandidateGenerator::kNeighbours);
  }
  return generators;
}

// One configuration's runs over the pipeline seeds, gathered as they come.
struct SweepEntry {
  inference::ReverseScoringOptions scoring;
  std::vector<nlohmann::json> per_seed;
  std::vector<inference::ReverseScoringResult> runs;
  std::vector<inference::OperatorIdentification> identifications;
};

}  // namespace

AmbiguitySweep RunAmbiguitySweep(const AmbiguitySweepOptions& options, const StudyContext& context) {
  options.Validate();
  std::vector<SweepEntry> entries;
  for (double scale : options.scales) {
    SweepEntry& e = entries.emplace_back();
    e.scoring = options.study.scoring;
    e.scoring.candidates.ambiguity_scale = scale;
  }
  if (options.neighbours) {
    SweepEntry& e = entries.emplace_back();
    e.scoring = options.study.scoring;
    e.scoring.candidates.generators = WithNeighbours(e.scoring.candidates.generators);
  }
  const std::vector<uint64_t>& seeds = options.study.seeds;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const StudyWorld w = MakeStudyWorld(options.study.world, seeds[i], {true, true, true}, context);
    const inference::OperatorIdentification identification = inference::IdentifyOperators(*w.habits, w.split.test);
    for (SweepEntry& e : entries) {
      nlohmann::json record = ScoreWorld(w, e.scoring, seeds[i], identification, e.runs, e.identifications);
      record["seed"] = seeds[i];
      e.per_seed.push_back(std::move(record));
    }
    context.Progress("pipeline seeds", static_cast<int64_t>(i) + 1, static_cast<int64_t>(seeds.size()));
  }
  AmbiguitySweep out;
  out.scales = options.scales;
  for (size_t c = 0; c < entries.size(); ++c) {
    SweepEntry& e = entries[c];
    nlohmann::json entry = SeededReport(e.per_seed, seeds, SeedScope::kPipeline);
    // The radius is a configuration, not a figure: kept per seed and (the mean) in config.
    for (size_t i = 0; i < e.runs.size(); ++i) entry["per_seed"][i]["ambiguity_radius"] = AmbiguityRadius({e.runs[i]});
    nlohmann::json config = e.scoring.ToJson();
    config.erase("seed");
    ScoringSummary summary = AddScoringSummary(entry, config, e.runs, e.identifications, SeedScope::kPipeline,
                                               options.study.intervals, e.scoring.calibration_threshold);
    entry["config"] = config;
    ScoringRuns runs = TypedRuns(std::move(e.runs), e.identifications, seeds, e.scoring, SeedScope::kPipeline,
                                 std::move(summary));
    if (c < options.scales.size()) {
      out.report["sweep"][FormatScale(options.scales[c])] = std::move(entry);
      out.sweep.push_back(std::move(runs));
    } else {
      out.report["neighbours"] = std::move(entry);
      out.neighbours = std::move(runs);
    }
  }
  out.report["scales"] = options.scales;
  MarkSeeded(out.report, seeds, SeedScope::kPipeline);
  StampReport(out.report, "ambiguity_sweep", context.command, options.ToJson());
  return out;
}

const ScoringRuns& AmbiguitySweep::at(double scale) const {
  for (size_t i = 0; i < scales.size(); ++i) {
    if (scales[i] == scale) return sweep[i];
  }
  std::string swept;
  for (double s : scales) swept += (swept.empty() ? "" : ", ") + FormatScale(s);
  hpn::internal::ThrowInvalidArgument("AmbiguitySweep::at", "scale",
                                      "is " + FormatScale(scale) + ", which was not swept (the scales: " + swept +
                                          "); add it to AmbiguitySweepOptions::scales.");
}

std::string FormatScale(double scale) {
  std::ostringstream text;
  text << scale;
  return text.str();
}

}  // namespace hpn::studies
