// hpn/studies/reverse_scoring_study.h: reverse scoring as a study (docs/method.md
// §2).
//
// ScoreOverSeeds scores fixed models on a test set once per seed, each seed drawing its
// own trials and candidates (std_over "candidates"), beside operator identification
// (which the seeds do not change) and the intervals of scoring_intervals.h: `hpn score`.
// The configuration carries the ambiguity radius the feasible generator used (the mean
// over seeds where pipeline seeds give each world its own).
//
// RunReverseScoringStudy is the main job on a generated world: the world, its split, f,
// the habit models (per operator and pooled), f's shuffle ratio and the scoring. With
// SeedScope::kCandidates one world (world_seed) is scored over the seeds (`hpn demo`);
// with kPipeline every seed draws its own world and trains its own models (the
// reverse_scoring notebook). Both run this one function.
//
// Both return the runs typed (ScoringRuns: each seed's ReverseScoringResult and operator
// identification, the intervals, the options) with the report, their serialisation:
//
//   ReverseScoringStudy s = RunReverseScoringStudy({}, {"demo", nullptr});
//   s.scoring.Mean(&ScoringRun::mass_lift);   s.scoring.intervals.win_rate;   s.scoring.report;
//   s.world.f;   // the first world's models, to save
#ifndef HPN_STUDIES_REVERSE_SCORING_STUDY_H_
#define HPN_STUDIES_REVERSE_SCORING_STUDY_H_

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/interventions.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/studies/scoring_corpus.h"
#include "hpn/studies/scoring_intervals.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

struct ScoringModels {
  inference::DynamicsView dynamics;
  inference::HabitsView habits;
  std::optional<inference::HabitsView> pooled;
};

// One seed's scoring: the scorer's result (with its trial records) and the operator
// identification beside it.
struct ScoringRun {
  inference::ReverseScoringResult result;
  inference::OperatorIdentification identification;

  // The report's figures of a run, by the name its key has.
  double mass_lift() const { return result.mass_lift; }
  double habit_specific_lift() const { return result.habit_specific_lift; }
  double win_rate() const { return result.win_rate; }
  double operator_id_top1() const { return identification.top1; }
};

// Reverse scoring over seeds, typed; `report` is its serialisation (kind "score" or
// "reverse_scoring").
struct ScoringRuns : SeededRuns<ScoringRun> {
  ScoringIntervalSet intervals;
  inference::ReverseScoringOptions options;  // as scored: the values; its pointers and callbacks cleared
  SeedScope scope = SeedScope::kCandidates;
  std::vector<std::string> warnings;         // the calibration guard's, as the report's "warnings"
};

// Progress: "score" in trials over all seeds.
ScoringRuns ScoreOverSeeds(const ScoringModels& models, const Dataset& test, inference::ReverseScoringOptions options,
                           const std::vector<uint64_t>& seeds, const IntervalOptions& intervals = {},
                           const StudyContext& context = {});
// The same on a test set gathered by ReadScoringCorpus (`hpn score` streams its --data).
ScoringRuns ScoreOverSeeds(const ScoringModels& models, const ScoringCorpus& test,
                           inference::ReverseScoringOptions options, const std::vector<uint64_t>& seeds,
                           const IntervalOptions& intervals = {}, const StudyContext& context = {});

// One row per trial and seed, atomically.
void WriteTrialsCsv(const ScoringRuns& scoring, const std::string& path);

struct ReverseScoringStudyOptions {
  StudyWorldOptions world = StudyWorldOptions::Default();
  inference::ReverseScoringOptions scoring;
  std::vector<uint64_t> seeds = {0, 1, 2};
  SeedScope scope = SeedScope::kCandidates;  // or kPipeline: a world, split and models per seed
  uint64_t world_seed = 0;  // kCandidates: the one world's seed
  IntervalOptions intervals;

  nlohmann::json ToJson() const;
};

struct ReverseScoringStudy {
  ScoringRuns scoring;    // typed; scoring.report is the report (kind "reverse_scoring")
  std::vector<inference::InterventionRatio> shuffle;  // f's shuffle ratio per world (one, or one per pipeline seed)
  StudyWorld world;       // the first seed's world with f, habits and pooled habits
};

ReverseScoringStudy RunReverseScoringStudy(const ReverseScoringStudyOptions& options, const StudyContext& context = {});

// The ambiguity sweep: how the readouts move with the feasible generator's radius. Per
// pipeline seed (world, split, f, g and pooled g drawn and trained per seed), the test
// set is scored once per ambiguity scale s (study.scoring's generators, the scale set to
// s), and once with `neighbours` in place of `feasible` (no radius). Each entry is a
// seeded scoring report (mean, std over the pipeline seeds, intervals).
struct AmbiguitySweepOptions {
  ReverseScoringStudyOptions study;  // world, scoring, the pipeline seeds, intervals
  std::vector<double> scales = {0.25, 0.5, 1.0, 2.0, 4.0};
  bool neighbours = true;

  void Validate() const;
  nlohmann::json ToJson() const;
};

// The sweep typed: the seeded scoring at every scale, in the order of `scales`, and with
// neighbours; `report` (kind "ambiguity_sweep") is their serialisation: {"scales": [...],
// "sweep": {"<s>": report, ...}, "neighbours": report}. An entry's own `report` is empty:
// the sweep's holds it, under "sweep"/"<s>" or "neighbours".
//
//   AmbiguitySweep s = RunAmbiguitySweep(options, context);
//   s.at(1.0).Mean(&ScoringRun::win_rate);   s.neighbours->intervals.mass_lift;
struct AmbiguitySweep {
  std::vector<double> scales;
  std::vector<ScoringRuns> sweep;         // sweep[i] at scales[i]
  std::optional<ScoringRuns> neighbours;  // when options.neighbours
  nlohmann::json report;

  // The runs at `scale`; throws std::invalid_argument naming the swept scales for another.
  const ScoringRuns& at(double scale) const;
};

// Progress: "pipeline seeds".
AmbiguitySweep RunAmbiguitySweep(const AmbiguitySweepOptions& options, const StudyContext& context = {});

// The key of scale s in the sweep: its shortest decimal ("0.25", "1", "4").
std::string FormatScale(double scale);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_REVERSE_SCORING_STUDY_H_
