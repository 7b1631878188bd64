// hpn/inference/scoring_metrics.h: the metrics of reverse scoring (docs/method.md
// §2.4-2.5): each trial's, and the result their means make.
//
// Per trial, from its candidates' scores (candidate_scorer.h) and the truth's slot m*:
//
//   mass_gt[P]        p_P(m*), p_P = softmax L_P (Posterior::FromLogJoint of LogJoint)
//   top1[P]           argmax_m p_P(m) = m*
//   wins              over each wrong operator k': 1 if log p_correct(m*) > log p_k'(m*),
//                     1/2 on a tie (compared in log space: masses near 1 round to 1)
//   gt_feasible       m* in F (f's chi-square region, feasible_set.h)
//   effective_chance  1 / |F u {m*}|: the chance level once physics has narrowed the set
//
// and over trials the means of per-trial values, one table of them (trial_metrics.h:
// mass_lift = correct - physics only; habit_specific_lift = correct - pooled; win_rate =
// wins / (K - 1); ...), and the K x K win matrix (row = true operator, column = prior).
// by_generator repeats every metric with each trial restricted to the truth and one
// generator's candidates (renormalised).
#ifndef HPN_INFERENCE_SCORING_METRICS_H_
#define HPN_INFERENCE_SCORING_METRICS_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/inference/candidate_scorer.h"
#include "hpn/inference/feasible_set.h"

namespace hpn::inference {

// A new field must join the list in reverse_scorer.cc that carries records between MPI ranks.
struct TrialRecord {
  int64_t trial = 0;
  int64_t transition = 0;      // column of the test table
  int64_t episode_id = 0;      // the target's episode (the unit of the bootstrap)
  int operator_id = 0;
  int task_id = 0;
  int true_index = 0;
  int num_candidates = 0;          // this set's size (below M where neighbours slots dropped)
  double mass_physics_only = 0.0;
  double mass_correct_habit = 0.0;
  double mass_wrong_habit = 0.0;   // mean over wrong operators; NaN with one operator
  double mass_pooled_habit = 0.0;  // NaN without a pooled prior
  bool top1_physics_only = false;
  bool top1_correct_habit = false;
  double top1_wrong_habit = 0.0;   // fraction of wrong operators whose top1 is m*; NaN with one
  bool top1_pooled_habit = false;
  double wins = 0.0;               // wrong operators beaten (ties 1/2)
  std::vector<double> win_against; // per prior k: 1, 1/2 or 0 (the win matrix's row)
  bool gt_feasible = false;
  double effective_chance = 0.0;   // 1 / |F u {m*}|
  int solver_failures = 0;
  int neighbour_slots = 0;         // the set's neighbours slots and how many were filled
  int neighbours_filled = 0;
};

// The metrics of one trial. Throws std::invalid_argument for a true index or operator
// outside the scores.
TrialRecord EvaluateTrial(const CandidateScores& scores, int true_index, int operator_id, double lambda,
                          const FeasibleSet& feasible);

// The scores of the candidates in `columns` only (in that order).
CandidateScores SelectCandidates(const CandidateScores& scores, const std::vector<int>& columns);

// Each generator's slots of one candidate set, the truth's among them in slot order (a
// generator's candidates are scored with the truth, renormalised over those):
// slot_generator[m] is slot m's generator index in 0..num_generators - 1, or -1 for a
// slot of no listed generator; the truth's own entry is ignored.
struct GeneratorColumns {
  std::vector<std::vector<int>> columns;  // per generator
  std::vector<int> true_column;           // the truth's position in each
};
GeneratorColumns SplitByGenerator(const std::vector<int>& slot_generator, int true_index, int num_generators);

struct GeneratorScoring;

struct ReverseScoringResult {
  int num_operators = 0;
  int num_candidates = 0;
  double mass_gt_physics_only = 0.0;
  double mass_gt_correct_habit = 0.0;
  double mass_gt_wrong_habit = 0.0;
  double mass_gt_pooled_habit = 0.0;  // NaN without a pooled prior
  double mass_lift = 0.0;
  double habit_specific_lift = 0.0;   // correct - pooled; NaN without a pooled prior
  double win_rate = 0.0;              // NaN with one operator
  Eigen::MatrixXd win_matrix;         // K x K; a row of NaN for an operator with no trial
  double top1_physics_only = 0.0;
  double top1_correct_habit = 0.0;
  double top1_wrong_habit = 0.0;
  double top1_pooled_habit = 0.0;
  double top1_chance = 0.0;           // mean of 1 / (the set's size): 1 / M for full sets
  double mean_candidates = 0.0;       // mean set size
  double neighbours_fill = std::numeric_limits<double>::quiet_NaN();  // filled / neighbours slots
  double gt_feasible = 0.0;
  double effective_chance = 0.0;
  // The fraction of the whole scored set's true transitions inside F (about the coverage
  // of F when f's noise model fits the data); NaN where it was not computed.
  double physics_calibration = std::numeric_limits<double>::quiet_NaN();
  int64_t solver_failures = 0;
  Eigen::VectorXd ambiguity_radius;  // r of the feasible generator (candidates.h); config
  std::vector<TrialRecord> trials;
  std::vector<GeneratorScoring> by_generator;  // in the order the generators were named

  // The report keys of docs/method.md: every row of TrialMetrics() at its key (mass_gt.*,
  // mass_lift, habit_specific_lift, win_rate, top1.*, gt_feasible, effective_chance,
  // mean_candidates), then win_matrix, the sizes, solver_failures, physics_calibration,
  // neighbours_fill and by_generator.<name>.<metric>; undefined figures null.
  nlohmann::json ToJson() const;
};

// The metrics of one generator's candidates alone (with the truth).
struct GeneratorScoring {
  std::string generator;
  ReverseScoringResult result;
};

// Means over the trials, in their order; num_candidates is the configured M. Throws
// std::invalid_argument for no trials.
ReverseScoringResult AggregateTrials(std::vector<TrialRecord> trials, int num_operators, int num_candidates,
                                     bool has_pooled);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_SCORING_METRICS_H_
