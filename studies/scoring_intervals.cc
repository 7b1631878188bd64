#include "hpn/studies/scoring_intervals.h"

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <string_view>
#include <utility>

#include "hpn/inference/trial_metrics.h"
#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/statistics.h"

namespace hpn::studies {

void IntervalOptions::Validate() const {
  hpn::internal::CheckPositive("IntervalOptions", "resamples", resamples);
  PercentileInterval({0.0}, level);  // throws for a level outside (0, 1)
}

nlohmann::json IntervalOptions::ToJson() const {
  return {{"resamples", resamples}, {"level", level}, {"seed", seed}};
}

namespace {

// The metrics given intervals, in ScoringIntervalSet's order: their per-trial values are
// the table's (trial_metrics.h), so each interval is about the very figure the report gives.
constexpr std::array<std::string_view, 3> kIntervalMetrics = {"mass_lift", "habit_specific_lift", "win_rate"};

// One episode's trials summed: the unit the bootstrap resamples.
struct Cluster {
  double trials = 0.0;
  std::array<double, kIntervalMetrics.size()> sums{};  // of each metric's per-trial value
};

nlohmann::json AsJson(const Interval& i) { return nlohmann::json::array({i.low, i.high}); }

}  // namespace

ScoringIntervalSet ScoringIntervals(const std::vector<inference::ReverseScoringResult>& runs,
                                    const std::vector<inference::OperatorIdentification>& identifications,
                                    bool runs_share_episodes, const IntervalOptions& options) {
  options.Validate();
  if (runs.empty()) hpn::internal::ThrowInvalidArgument("ScoringIntervals", "runs", "is empty.");
  const int k = runs.front().num_operators;
  const bool has_pooled = std::isfinite(runs.front().mass_gt_pooled_habit);
  // groups[g] holds the episode clusters of one independent group: all runs together when
  // they scored the same episodes (an episode's trials of every run form one cluster),
  // else one group per run.
  std::vector<const inference::TrialMetric*> metrics;
  for (const std::string_view key : kIntervalMetrics) metrics.push_back(&inference::FindTrialMetric(key));
  std::vector<std::map<int64_t, Cluster>> groups(runs_share_episodes ? 1 : runs.size());
  for (size_t run = 0; run < runs.size(); ++run) {
    for (const inference::TrialRecord& t : runs[run].trials) {
      Cluster& c = groups[runs_share_episodes ? 0 : run][t.episode_id];
      c.trials += 1.0;
      for (size_t m = 0; m < metrics.size(); ++m) {
        if (metrics[m]->defined(k, has_pooled)) c.sums[m] += metrics[m]->value(t, k);
      }
    }
  }
  std::vector<std::vector<Cluster>> clusters;
  int64_t num_clusters = 0;
  for (const auto& group : groups) {
    clusters.emplace_back();
    for (const auto& [episode, c] : group) clusters.back().push_back(c);
    num_clusters += static_cast<int64_t>(group.size());
  }

  // Two levels when the runs are independent pipelines: draw the runs with replacement,
  // then the episodes within each drawn run, so the spread between pipelines counts.
  std::mt19937_64 rng(options.seed);
  std::array<std::vector<double>, kIntervalMetrics.size()> replicates;  // per metric
  for (int b = 0; b < options.resamples; ++b) {
    Cluster sum;
    const std::vector<int64_t> drawn_groups =
        clusters.size() == 1 ? std::vector<int64_t>{0}
                             : SampleWithReplacement(clusters.size(), static_cast<int64_t>(clusters.size()), rng);
    for (int64_t g : drawn_groups) {
      const std::vector<Cluster>& group = clusters[g];
      for (int64_t i : SampleWithReplacement(group.size(), static_cast<int64_t>(group.size()), rng)) {
        sum.trials += group[i].trials;
        for (size_t m = 0; m < metrics.size(); ++m) sum.sums[m] += group[i].sums[m];
      }
    }
    for (size_t m = 0; m < metrics.size(); ++m) replicates[m].push_back(sum.sums[m] / sum.trials);
  }
  const auto interval = [&](size_t m) {
    return metrics[m]->defined(k, has_pooled) ? std::optional<Interval>(PercentileInterval(replicates[m], options.level))
                                              : std::nullopt;
  };
  ScoringIntervalSet out;
  out.level = options.level;
  out.runs_share_episodes = runs_share_episodes;
  out.num_episodes_resampled = num_clusters;
  out.mass_lift = interval(0).value();  // mass_lift's scope is kAlways
  out.habit_specific_lift = interval(1);
  out.win_rate = interval(2);
  if (!identifications.empty()) {
    const inference::OperatorIdentification pooled = inference::PoolIdentifications(identifications);
    if (pooled.num_episodes > 0) {
      out.operator_id_top1 = ClopperPearsonInterval(pooled.num_correct, pooled.num_episodes, options.level);
    }
  }
  return out;
}

namespace {

constexpr const char* kSharedEpisodesMethod =
    "percentile bootstrap over test episodes; Clopper-Pearson for operator_id_top1";
constexpr const char* kIndependentRunsMethod =
    "percentile bootstrap over runs, then test episodes within each; Clopper-Pearson for operator_id_top1";

std::optional<Interval> IntervalFromJson(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return Interval{j.at(0).get<double>(), j.at(1).get<double>()};
}

}  // namespace

nlohmann::json ScoringIntervalSet::ToJson() const {
  const auto json_of = [](const std::optional<Interval>& i) { return i ? AsJson(*i) : nlohmann::json(nullptr); };
  const std::optional<bool> above = win_rate_above_half();
  return {{"level", level},
          {"method", runs_share_episodes ? kSharedEpisodesMethod : kIndependentRunsMethod},
          {"num_episodes_resampled", num_episodes_resampled},
          {"mass_lift", AsJson(mass_lift)},
          {"habit_specific_lift", json_of(habit_specific_lift)},
          {"win_rate", json_of(win_rate)},
          {"win_rate_above_half", above ? nlohmann::json(*above) : nlohmann::json(nullptr)},
          {"operator_id_top1", json_of(operator_id_top1)}};
}

ScoringIntervalSet ScoringIntervalSet::FromJson(const nlohmann::json& j) {
  ScoringIntervalSet out;
  out.level = j.at("level").get<double>();
  out.runs_share_episodes = j.at("method").get<std::string>() == kSharedEpisodesMethod;
  out.num_episodes_resampled = j.at("num_episodes_resampled").get<int64_t>();
  const std::optional<Interval> mass_lift = IntervalFromJson(j.at("mass_lift"));
  if (!mass_lift) {
    hpn::internal::ThrowInvalidArgument("ScoringIntervalSet::FromJson", "mass_lift",
                                        "is null, but every scoring report gives its interval.");
  }
  out.mass_lift = *mass_lift;
  out.habit_specific_lift = IntervalFromJson(j.at("habit_specific_lift"));
  out.win_rate = IntervalFromJson(j.at("win_rate"));
  out.operator_id_top1 = IntervalFromJson(j.at("operator_id_top1"));
  return out;
}

}  // namespace hpn::studies
