// hpn/studies/scoring_intervals.h: confidence intervals of the reverse-scoring readouts
// (docs/method.md §2.6).
//
// Beside the std over seeds, a report gives a `level` (default 95%) interval for:
//   mass_lift, habit_specific_lift, win_rate   percentile bootstrap over episodes: the
//                                              trials of one test episode are resampled
//                                              together (they share an operator, a task
//                                              and nearby states, so they are not
//                                              independent). Runs that scored the same
//                                              episodes (candidate seeds) share each
//                                              episode's cluster; independent runs
//                                              (pipeline seeds) are drawn first, then
//                                              episodes within each
//   operator_id_top1                           exact binomial (Clopper-Pearson) over the
//                                              identified episodes
// and whether the win rate is above 1/2 at that level (its interval's low end > 0.5).
#ifndef HPN_STUDIES_SCORING_INTERVALS_H_
#define HPN_STUDIES_SCORING_INTERVALS_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/statistics.h"

namespace hpn::studies {

struct IntervalOptions {
  int resamples = 1000;  // bootstrap replicates
  double level = 0.95;
  uint64_t seed = 0;     // of the resampling

  // Throws std::invalid_argument for resamples < 1 or a level outside (0, 1).
  void Validate() const;
  nlohmann::json ToJson() const;
};

// A report's intervals, typed: each figure's `level` interval, none where the figure is
// undefined for the data (no pooled prior, one operator, no identification).
struct ScoringIntervalSet {
  double level = 0.95;
  bool runs_share_episodes = true;  // one bootstrap over episodes, or runs then episodes
  int64_t num_episodes_resampled = 0;
  Interval mass_lift;
  std::optional<Interval> habit_specific_lift;
  std::optional<Interval> win_rate;
  std::optional<Interval> operator_id_top1;  // Clopper-Pearson over the identified episodes

  // Whether the win rate is above 1/2 at the level (its interval's low end > 0.5).
  std::optional<bool> win_rate_above_half() const {
    return win_rate ? std::optional<bool>(win_rate->low > 0.5) : std::nullopt;
  }
  // The report's "intervals": {"level", "method", "num_episodes_resampled", "mass_lift":
  // [low, high], ..., "win_rate_above_half"}, null where a figure has none.
  nlohmann::json ToJson() const;
  // The inverse, for a saved report (the ladder reads them); throws nlohmann's errors for
  // a layout ToJson does not write, std::invalid_argument for a null mass_lift.
  static ScoringIntervalSet FromJson(const nlohmann::json& j);
};

// `runs` are the scored runs (their trial records); `identifications` the distinct
// operator identifications behind them (one when every run scored the same models on the
// same episodes); `runs_share_episodes` says whether the runs scored the same test
// episodes (candidate seeds) or each its own (pipeline seeds).
ScoringIntervalSet ScoringIntervals(const std::vector<inference::ReverseScoringResult>& runs,
                                    const std::vector<inference::OperatorIdentification>& identifications,
                                    bool runs_share_episodes, const IntervalOptions& options);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_SCORING_INTERVALS_H_
