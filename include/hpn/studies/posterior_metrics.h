// hpn/studies/posterior_metrics.h: reverse scoring's metrics from log-likelihoods
// computed anywhere (docs/method.md §2.4-2.6), so a model trained in another framework
// gets hpn's posterior analysis: hpn.posterior_metrics in Python.
//
// Each trial is one candidate set of M pasts with the truth at true_index[t]; the
// caller gives every candidate's l_phys and l_hab(.; k) (and optionally the pooled
// prior's, f's squared Mahalanobis distances, each slot's generator, each trial's
// episode). The report has the keys and nesting of `hpn score`'s (one run, so no std):
// the metrics of scoring_metrics.h, by_generator where generators are given,
// gt_feasible and effective_chance where distances are given, operator identification
// (argmax_k of sum over an episode's trials of l_hab(m*; k)) and the bootstrap intervals
// over episodes where episodes are given (without them each trial is its own cluster).
//
//   GivenScores given;  given.trials = ...;  given.true_index = ...;  given.operator_ids = ...;
//   nlohmann::json report = PosteriorMetrics(given, {});   // report["mass_lift"]
#ifndef HPN_STUDIES_POSTERIOR_METRICS_H_
#define HPN_STUDIES_POSTERIOR_METRICS_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/candidate_scorer.h"
#include "hpn/studies/scoring_intervals.h"

namespace hpn::studies {

struct GivenScores {
  // One per trial: physics (M), habit (K x M), pooled (M, or empty), mahalanobis2 (M,
  // or empty in every trial when distances are not known).
  std::vector<inference::CandidateScores> trials;
  std::vector<int> true_index;    // per trial, in 0..M - 1
  std::vector<int> operator_ids;  // per trial, in 0..K - 1
  std::vector<int64_t> episode_ids;             // per trial, or empty
  std::vector<std::vector<int>> generators;     // per trial, each slot's index into generator_names; or empty
  std::vector<std::string> generator_names;
  int state_dim = 0;  // dim z, the chi-square degrees of freedom of F; needed with mahalanobis2
};

struct PosteriorMetricsOptions {
  double lambda = 1.0;                 // habit weight
  double feasible_probability = 0.99;  // coverage of F
  IntervalOptions intervals;

  nlohmann::json ToJson() const;
};

// Kind "posterior_metrics". Throws std::invalid_argument naming the trial and candidate
// for sizes that disagree, an index out of range, a log-likelihood or distance that is
// NaN or Inf, an episode whose trials name two operators.
nlohmann::json PosteriorMetrics(const GivenScores& given, const PosteriorMetricsOptions& options);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_POSTERIOR_METRICS_H_
