// hpn/studies/readout_studies.h: the readouts of docs/method.md §3 as studies over seeds.
//
//   InterventionsOverSeeds   shuffle, mix, swap_user, zero ratios of f        (`hpn intervene`)
//   PredictiveSpreadOverSeeds  the predictive spread of f, three conditions    (`hpn intervene --spread`)
//   MultistepOverSeeds       f unrolled H steps, shuffled / true sequences     (`hpn multistep`)
//   LouoOverSeeds            leave one operator out: f from others vs self     (`hpn louo`)
//   FingerprintOverSeeds     operators from a pooled policy's residuals        (`hpn fingerprint`)
//
// Each gives a seeded, stamped report (seeded_runs.h) whose std_over says what a seed
// redraws: the evaluation's draws for the first two and the fingerprint's scramble,
// the halves and every f's training for louo; each returns it with its typed runs
// (SeededRuns).
#ifndef HPN_STUDIES_READOUT_STUDIES_H_
#define HPN_STUDIES_READOUT_STUDIES_H_

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/interventions.h"
#include "hpn/inference/predictive_spread.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/multistep.h"
#include "hpn/inference/fingerprint.h"
#include "hpn/models/dynamics/louo.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

// The interventions over seeds; report is kind "intervene".
struct InterventionsStudy : SeededRuns<inference::InterventionFigures> {
  std::optional<inference::InterventionReport> first;  // the first seed's per-item records (none on a rank without seeds)
};
// The predictive spread per seed (the states and draws); report is {"habit_mixture",
// "true_action", "idle", "states", ...} as means with "std" and "config", without
// "per_seed" and no stamp (it goes into another report).
SeededRuns<inference::PredictiveSpread> PredictiveSpreadOverSeeds(inference::DynamicsView dynamics, const TransitionTable& data,
                                         inference::PredictiveSpreadOptions options, const std::vector<uint64_t>& seeds);

InterventionsStudy InterventionsOverSeeds(inference::DynamicsView dynamics, const TransitionTable& data,
                                          inference::InterventionOptions options, const std::vector<uint64_t>& seeds,
                                          const StudyContext& context = {});

// kind "multistep"
SeededRuns<inference::MultistepFigures> MultistepOverSeeds(inference::DynamicsView dynamics, const Dataset& data,
                                  inference::MultistepOptions options, const std::vector<uint64_t>& seeds,
                                  const StudyContext& context = {});

// kind "louo". Progress: "louo" in trained models over all seeds.
SeededRuns<models::LouoFigures> LouoOverSeeds(const Dataset& data, models::LouoOptions options, const std::vector<uint64_t>& seeds,
                             const StudyContext& context = {});

// kind "fingerprint"; `pooled` is read at its kAnyOperator prior. The runs of other ranks
// (read from their records) have no `predicted`.
SeededRuns<inference::FingerprintResult> FingerprintOverSeeds(inference::HabitsView pooled, const Dataset& data,
                                    const std::vector<uint64_t>& seeds, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_READOUT_STUDIES_H_
