#include "hpn/inference/trial_metrics.h"

#include <array>
#include <string>

#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

using R = ReverseScoringResult;
using enum MetricScope;

constexpr std::array kMetrics = {
    TrialMetric{"mass_gt.physics_only", kAlways, [](const TrialRecord& t, int) { return t.mass_physics_only; },
                &R::mass_gt_physics_only},
    TrialMetric{"mass_gt.correct_habit", kAlways, [](const TrialRecord& t, int) { return t.mass_correct_habit; },
                &R::mass_gt_correct_habit},
    TrialMetric{"mass_gt.wrong_habit", kWrongOperators, [](const TrialRecord& t, int) { return t.mass_wrong_habit; },
                &R::mass_gt_wrong_habit},
    TrialMetric{"mass_gt.pooled_habit", kPooledPrior, [](const TrialRecord& t, int) { return t.mass_pooled_habit; },
                &R::mass_gt_pooled_habit},
    // What the correct habit adds to physics alone, and to a prior blind to the operator.
    TrialMetric{"mass_lift", kAlways,
                [](const TrialRecord& t, int) { return t.mass_correct_habit - t.mass_physics_only; }, &R::mass_lift},
    TrialMetric{"habit_specific_lift", kPooledPrior,
                [](const TrialRecord& t, int) { return t.mass_correct_habit - t.mass_pooled_habit; },
                &R::habit_specific_lift},
    // The fraction of wrong operators the correct prior beats (ties 1/2).
    TrialMetric{"win_rate", kWrongOperators, [](const TrialRecord& t, int k) { return t.wins / (k - 1); },
                &R::win_rate},
    TrialMetric{"top1.physics_only", kAlways, [](const TrialRecord& t, int) { return static_cast<double>(t.top1_physics_only); },
                &R::top1_physics_only},
    TrialMetric{"top1.correct_habit", kAlways,
                [](const TrialRecord& t, int) { return static_cast<double>(t.top1_correct_habit); }, &R::top1_correct_habit},
    TrialMetric{"top1.wrong_habit", kWrongOperators, [](const TrialRecord& t, int) { return t.top1_wrong_habit; },
                &R::top1_wrong_habit},
    TrialMetric{"top1.pooled_habit", kPooledPrior,
                [](const TrialRecord& t, int) { return static_cast<double>(t.top1_pooled_habit); }, &R::top1_pooled_habit},
    TrialMetric{"top1.chance", kAlways, [](const TrialRecord& t, int) { return 1.0 / t.num_candidates; },
                &R::top1_chance},
    TrialMetric{"gt_feasible", kAlways, [](const TrialRecord& t, int) { return static_cast<double>(t.gt_feasible); },
                &R::gt_feasible},
    TrialMetric{"effective_chance", kAlways, [](const TrialRecord& t, int) { return t.effective_chance; },
                &R::effective_chance},
    TrialMetric{"mean_candidates", kAlways, [](const TrialRecord& t, int) { return static_cast<double>(t.num_candidates); },
                &R::mean_candidates},
};

}  // namespace

std::span<const TrialMetric> TrialMetrics() { return kMetrics; }

const TrialMetric& FindTrialMetric(std::string_view key) {
  std::string keys;
  for (const TrialMetric& m : kMetrics) {
    if (m.key == key) return m;
    keys += keys.empty() ? m.key : std::string(", ") + m.key;
  }
  hpn::internal::ThrowInvalidArgument("FindTrialMetric", "'" + std::string(key) + "' is not a trial metric; the metrics are " +
                                                             keys + ".");
}

}  // namespace hpn::inference
