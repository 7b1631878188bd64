// hpn/inference/trial_metrics.h: the table of reverse scoring's averaged metrics
// (docs/method.md §2.4-2.5). Each row is one metric, written once: its report key, its
// value in one trial, when it is defined, and the field of ReverseScoringResult that holds
// its mean over trials. AggregateTrials, ReverseScoringResult::ToJson and the bootstrap
// intervals (studies/scoring_intervals.h) all read the rows, so a metric's formula and its
// key cannot drift apart between them.
//
//   for (const TrialMetric& m : TrialMetrics()) report[m.key] = result.*m.mean;
//   const TrialMetric& lift = FindTrialMetric("mass_lift");
//   double l = lift.value(record, num_operators);   // correct - physics only, this trial
//
// The figures that are not means of per-trial values are written beside the table:
// win_matrix (per operator pair), neighbours_fill (filled over offered slots, summed first),
// solver_failures (a count), and the sizes.
#ifndef HPN_INFERENCE_TRIAL_METRICS_H_
#define HPN_INFERENCE_TRIAL_METRICS_H_

#include <span>
#include <string_view>

#include "hpn/inference/scoring_metrics.h"

namespace hpn::inference {

// When a metric is defined; outside, its mean is NaN and its report value null.
enum class MetricScope {
  kAlways,
  kWrongOperators,  // more than one operator: there is a wrong habit to compare with
  kPooledPrior,     // the scoring had a pooled prior
};

struct TrialMetric {
  const char* key;  // the report key; '.' between levels ("mass_gt.physics_only")
  MetricScope scope;
  double (*value)(const TrialRecord& trial, int num_operators);
  double ReverseScoringResult::*mean;  // where AggregateTrials puts the mean over trials

  bool defined(int num_operators, bool has_pooled) const {
    return scope == MetricScope::kAlways || (scope == MetricScope::kWrongOperators && num_operators > 1) ||
           (scope == MetricScope::kPooledPrior && has_pooled);
  }
};

// Every row, in report order.
std::span<const TrialMetric> TrialMetrics();
// The row of `key`; throws std::invalid_argument naming the keys for another.
const TrialMetric& FindTrialMetric(std::string_view key);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_TRIAL_METRICS_H_
