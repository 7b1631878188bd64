#include "hpn/studies/outcomes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hpn/internal/check.h"

namespace hpn::studies {

namespace {

std::string Figure(double v, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

double At(const nlohmann::json& report, const nlohmann::json::json_pointer& key) { return report.at(key).get<double>(); }

using Ptr = nlohmann::json::json_pointer;

// A notebook's "outcome" figures, read back by their field table.
template <typename Figures>
Figures OutcomeOf(const nlohmann::json& report) {
  return internal::FieldsFromJson<Figures>(report.at("outcome"));
}

// A ratio whose expected effect is far above 1.
Outcome RatioOutcome(double ratio, double strong_above, const std::string& what) {
  const std::string figures = what + " is " + Figure(ratio) + "x";
  if (ratio > strong_above) return {"strong", figures + " (strong above " + Figure(strong_above) + "x)."};
  if (ratio > 1.1) return {"partial", figures + ": above 1.1x, not above " + Figure(strong_above) + "x."};
  if (ratio >= 0.9) return {"weak", figures + ": within 0.9-1.1x, no effect."};
  return {"opposite", figures + ": below 0.9x, against the expected direction."};
}

std::string YesNo(bool b) { return b ? "yes" : "no"; }

}  // namespace

Outcome ShuffleRatioOutcome(double shuffle_ratio) {
  return RatioOutcome(shuffle_ratio, 10.0, "f's error with shuffled actions over its error with the true ones");
}

Outcome ShuffleRatioOutcome(const nlohmann::json& r) { return ShuffleRatioOutcome(At(r, Ptr("/ratios/shuffle"))); }

Outcome SwapUserOutcome(const nlohmann::json& r) { return SwapUserOutcome(At(r, Ptr("/outcome/swap_user_over_shuffle"))); }

Outcome SwapUserOutcome(double v) {
  const double off = std::abs(std::log(v));
  const std::string figures = "swap_user is " + Figure(v, 2) + " of shuffle (paper ~1)";
  if (off < std::log(1.5)) return {"strong", figures + ": within 1.5x of it."};
  if (off < std::log(5.0)) return {"partial", figures + ": within 5x of it, not 1.5x."};
  return {"weak", figures + ": more than 5x apart."};
}

MultistepOutcomeFigures ReadMultistep(const SeededRuns<inference::MultistepFigures>& study) {
  const auto at = [&](const char* h) {
    if (study.runs.empty() || !study.runs.front().ratios.contains(h)) {
      hpn::internal::ThrowInvalidArgument("ReadMultistep", "horizons",
                                          std::string("lack H = ") + h + "; the rule reads H = 1, 5 and 10.");
    }
    return study.Mean([h](const inference::MultistepFigures& r) { return r.ratios.at(h); });
  };
  return {at("1"), at("5"), at("10")};
}

Outcome MultistepOutcome(const MultistepOutcomeFigures& f) {
  const std::string figures = "the shuffled / true ratio is " + Figure(f.h1) + " / " + Figure(f.h5) + " / " +
                              Figure(f.h10) + " at H = 1 / 5 / 10";
  if (f.h1 > 1.1 && f.grows_with_horizon()) return {"strong", figures + ": above 1.1 and growing with H, as in the paper."};
  if (f.h10 > 1.1) return {"partial", figures + ": above 1.1 at H = 10 but not growing with H from above 1.1."};
  return {"weak", figures + ": not above 1.1 at H = 10."};
}

Outcome MultistepOutcome(const nlohmann::json& r) {
  return MultistepOutcome(internal::FieldsFromJson<MultistepOutcomeFigures>(r));
}

Outcome LouoOutcome(const LouoOutcomeFigures& f) {
  const std::string figures = "pooled others reach " + Figure(f.pooled_others, 2) + "x of MSE_self, a single other " +
                              Figure(f.single_other, 2) + "x";
  if (f.pooled_others_below_self() && f.single_other_above_self()) {
    return {"strong", figures + ": the physics transfers across operators (pooled < 1 < single)."};
  }
  if (f.pooled_others_below_self()) return {"partial", figures + ": pooled others below 1, a single other not above."};
  return {"weak", figures + ": pooled others not below MSE_self."};
}

Outcome LouoOutcome(const nlohmann::json& r) {
  return LouoOutcome(internal::FieldsFromJson<LouoOutcomeFigures>(r));
}

FingerprintFigures ReadFingerprint(const SeededRuns<inference::FingerprintResult>& study) {
  using inference::FingerprintResult;
  return {study.Mean(&FingerprintResult::accuracy), study.Mean(&FingerprintResult::majority),
          study.Mean(&FingerprintResult::scramble)};
}

Outcome FingerprintOutcome(const FingerprintFigures& f) {
  const std::string figures = "accuracy " + Figure(f.accuracy) + " against the majority share " + Figure(f.majority) +
                              ", scramble " + Figure(f.scramble);
  if (f.above_majority() && f.scramble_below_majority()) {
    return {"strong", figures + ": above the majority, the scramble below it."};
  }
  if (f.above_majority()) return {"partial", figures + ": above the majority, the scramble not below it."};
  return {"weak", figures + ": not above the majority."};
}

Outcome FingerprintOutcome(const nlohmann::json& r) {
  return FingerprintOutcome(internal::FieldsFromJson<FingerprintFigures>(r));
}

ReverseScoringChecks CheckReverseScoring(const ScoringIntervalSet& ci) {
  return {ci.win_rate_above_half().value_or(false), ci.win_rate && ci.win_rate->high < 0.5,
          ci.habit_specific_lift && ci.habit_specific_lift->low > 0.0};
}

Outcome ReverseScoringOutcome(double win_rate, double habit_specific_lift, const ScoringIntervalSet& intervals) {
  const ReverseScoringChecks checks = CheckReverseScoring(intervals);
  const std::string figures =
      "at s = 1 the win rate is " + Figure(win_rate) + " and the habit-specific lift " + Figure(habit_specific_lift, 2);
  if (checks.win_rate_above_half && checks.habit_specific_lift_above_zero) {
    return {"strong", figures + ": both intervals above (1/2 and 0)."};
  }
  if (checks.win_rate_above_half) {
    return {"partial", figures + ": the win rate's interval above 1/2, the habit-specific lift's not above 0."};
  }
  if (checks.win_rate_below_half) return {"opposite", figures + ": the win rate's interval below 1/2."};
  return {"weak", figures + ": the win rate's interval holds 1/2."};
}

Outcome ReverseScoringOutcome(const nlohmann::json& r) {
  const nlohmann::json& main = r.at("sweep").at("1");
  return ReverseScoringOutcome(main.at("win_rate").get<double>(), main.at("habit_specific_lift").get<double>(),
                               ScoringIntervalSet::FromJson(main.at("intervals")));
}

LowShotFigures ReadLowShot(const LowShotStudy& study) {
  const auto mse = [&](models::AdaptationRegime regime, int n) {
    return study.at(regime, n).Mean(&AdaptationErrors::heldout_mse);
  };
  using models::AdaptationRegime;
  if (study.budgets.empty()) hpn::internal::ThrowInvalidArgument("ReadLowShot", "budgets", "is empty: the rule reads the lowest N.");
  const int low = study.budgets.front(), high = study.budgets.back();
  const double freeze_low = mse(AdaptationRegime::kFreeze, low), scratch_low = mse(AdaptationRegime::kScratch, low);
  return {scratch_low / freeze_low, freeze_low <= scratch_low,
          mse(AdaptationRegime::kFreeze, high) <= mse(AdaptationRegime::kScratch, high)};
}

Outcome LowShotOutcome(const LowShotFigures& f) {
  const double g = f.freeze_gain_at_lowest_n;
  const std::string figures = "at the lowest N scratch's error is " + Figure(g, 3) + "x freeze's";
  if (g > 1.5) return {"strong", figures + ": freeze leads (above 1.5x)."};
  if (g >= 1.0) return {"partial", figures + ": freeze at most scratch, by less than 1.5x."};
  if (g < 2.0 / 3.0) return {"opposite", figures + ": scratch leads by more than 1.5x."};
  return {"weak", figures + ": scratch slightly ahead."};
}

Outcome LowShotOutcome(const nlohmann::json& r) {
  return LowShotOutcome(OutcomeOf<LowShotFigures>(r));
}

std::vector<double> FinetuneOverFreeze(const LowShotStudy& study) {
  std::vector<double> ratios;
  for (const int n : study.budgets) {
    ratios.push_back(study.at(models::AdaptationRegime::kFinetune, n).Mean(&AdaptationErrors::clean_physics_mse) /
                     study.at(models::AdaptationRegime::kFreeze, n).Mean(&AdaptationErrors::clean_physics_mse));
  }
  return ratios;
}

CorruptedAdaptationFigures ReadCorruptedAdaptation(const LowShotStudy& study) {
  double smallest = std::numeric_limits<double>::infinity();
  for (const double ratio : FinetuneOverFreeze(study)) smallest = std::min(smallest, ratio);
  return {smallest > 1.0, smallest};
}

Outcome CorruptedAdaptationOutcome(const CorruptedAdaptationFigures& f) {
  const double v = f.smallest_ratio;
  const std::string figures = "finetune's clean-physics error is at least " + Figure(v, 3) + "x freeze's";
  if (v > 10.0) return {"strong", figures + " (above 10x at every N)."};
  if (v > 1.0) return {"partial", figures + ": freeze cleaner at every N, not by 10x."};
  if (v < 1.0 / 1.5) return {"opposite", figures + ": finetune cleaner by more than 1.5x somewhere."};
  return {"weak", figures + ": not cleaner at every N."};
}

Outcome CorruptedAdaptationOutcome(const nlohmann::json& r) {
  return CorruptedAdaptationOutcome(OutcomeOf<CorruptedAdaptationFigures>(r));
}

CommandInterfaceFigures ReadCommandInterface(const CommandInterfaceStudy& study) {
  std::vector<double> mse;
  for (const AdaptationRuns& runs : study.by_level) mse.push_back(runs.Mean(&AdaptationErrors::heldout_mse));
  return {std::is_sorted(mse.begin(), mse.end()), mse.back() / study.physics_with_true_actions()};
}

Outcome CommandInterfaceOutcome(const CommandInterfaceFigures& f) {
  const std::string figures = std::string("the order oracle <= mid <= coarse ") +
                              (f.coarser_is_worse ? "holds" : "does not hold") + " and freeze + g with coarse u is " +
                              Figure(f.coarse_over_physics, 3) + "x f* with the true actions";
  if (f.coarser_is_worse && f.coarse_over_physics > 3.0) {
    return {"strong", figures + ": the interface, not the physics, loses (above 3x)."};
  }
  if (f.coarser_is_worse) return {"partial", figures + ": ordered, not above 3x."};
  return {"weak", figures + "."};
}

Outcome CommandInterfaceOutcome(const nlohmann::json& r) {
  return CommandInterfaceOutcome(OutcomeOf<CommandInterfaceFigures>(r));
}

HingeSweepFigures ReadHingeSweep(const HingeSweep& sweep) {
  hpn::internal::CheckSizeMatch("ReadHingeSweep", "settings", sweep.settings.size(), "off, moderate and over-hard", 3);
  const auto ratio = [&](size_t i) { return sweep.settings[i].shuffle_ratio; };
  const auto gain = [&](size_t i) { return sweep.settings[i].runs.Mean(&HingeRun::freeze_gain); };
  return {ratio(1) >= 0.5 * ratio(0) && gain(1) >= 0.8 * gain(0), gain(2) < gain(1), ratio(2) >= 0.5 * ratio(0)};
}

Outcome HingeSweepOutcome(const HingeSweepFigures& f) {
  const bool a = f.moderate_keeps_ratio_and_gain, b = f.over_hard_loses_gain, c = f.over_hard_keeps_ratio;
  const int agree = a + b + c;
  const std::string figures = "moderate keeps ratio and gain: " + YesNo(a) + "; over-hard loses gain: " + YesNo(b) +
                              ", keeps ratio: " + YesNo(c);
  if (agree == 3) return {"strong", figures + " (all three as in the paper)."};
  if (agree == 2) return {"partial", figures + " (two of three)."};
  return {"weak", figures + " (at most one of three)."};
}

Outcome HingeSweepOutcome(const nlohmann::json& r) {
  return HingeSweepOutcome(OutcomeOf<HingeSweepFigures>(r));
}

FlowToysFigures ReadFlowToys(const FlowToyStudy& icfm, const FlowToyStudy& otcfm) {
  return {otcfm.Mean(&FlowToyFigures::w2) <= icfm.Mean(&FlowToyFigures::w2),
          otcfm.Mean(&FlowToyFigures::nfe) < icfm.Mean(&FlowToyFigures::nfe)};
}

Outcome FlowToysOutcome(const FlowToysFigures& f) {
  const bool w = f.otcfm_w2_at_most_icfm, n = f.otcfm_fewer_nfe;
  const std::string figures = "OT-CFM's W2 at most I-CFM's: " + YesNo(w) + "; fewer NFE: " + YesNo(n);
  if (w && n) return {"strong", figures + "."};
  if (w || n) return {"partial", figures + " (one of two)."};
  return {"weak", figures + "."};
}

Outcome FlowToysOutcome(const nlohmann::json& r) {
  return FlowToysOutcome(OutcomeOf<FlowToysFigures>(r));
}

Outcome FlowPhysicsShuffleOutcome(double ratio) {
  return RatioOutcome(ratio, 10.0, "the physics flow's CFM loss with shuffled actions over true");
}

Outcome FlowPhysicsShuffleOutcome(const nlohmann::json& r) {
  return FlowPhysicsShuffleOutcome(At(r, Ptr("/ratios/cfm_shuffle")));
}

FlowAdaptationFigures ReadFlowAdaptation(const SeededRuns<FlowAdaptationRun>& study, const std::vector<int>& budgets) {
  using models::AdaptationRegime;
  FlowAdaptationFigures f;
  f.budgets = static_cast<int>(budgets.size());
  for (int n : budgets) {
    const auto mean = [&](AdaptationRegime regime, double FlowAdaptationResult::*x) {
      return study.Mean([&](const FlowAdaptationRun& r) { return r.At(n, regime).*x; });
    };
    f.freeze_better_next_state_at += mean(AdaptationRegime::kFreeze, &FlowAdaptationResult::next_state_mse) <
                                     mean(AdaptationRegime::kScratch, &FlowAdaptationResult::next_state_mse);
    f.freeze_better_log_density_at += mean(AdaptationRegime::kFreeze, &FlowAdaptationResult::heldout_log_density) >
                                      mean(AdaptationRegime::kScratch, &FlowAdaptationResult::heldout_log_density);
  }
  return f;
}

Outcome FlowPhysicsAdaptationOutcome(const FlowAdaptationFigures& f) {
  const int m = f.freeze_better_next_state_at, d = f.freeze_better_log_density_at, n = f.budgets;
  const std::string figures = "freeze + g beats scratch in next-state MSE at " + std::to_string(m) + " of " +
                              std::to_string(n) + " budgets and in log-density at " + std::to_string(d);
  if (m == n && d == n) return {"strong", figures + "."};
  if (m == n || d == n) return {"partial", figures + " (one of the two at every budget)."};
  return {"weak", figures + "."};
}

Outcome FlowPhysicsAdaptationOutcome(const nlohmann::json& r) {
  return FlowPhysicsAdaptationOutcome(OutcomeOf<FlowAdaptationFigures>(r));
}

CrossTaskFigures ReadCrossTask(const SeededRuns<CrossTaskRun>& study) {
  CrossTaskFigures means;
  std::apply([&](const auto&... field) { ((means.*field.member = study.Mean(field.member)), ...); },
             CrossTaskFigures::Fields());
  return means;
}

Outcome CrossTaskHabitOutcome(const CrossTaskFigures& m) {
  const double win = m.win_rate_held_out, ratio = m.habit_mse_ratio;
  const std::string figures = "the correct operator's habit, trained without the task, wins " + Figure(win) +
                              " of the pairwise comparisons on it (in-task " + Figure(m.win_rate_in_task) +
                              "), at an action MSE ratio of " + Figure(ratio) + "x";
  if (win >= 0.65 && ratio <= 1.5) return {"strong", figures + ": the habit carries to an unseen task (win >= 0.65, ratio <= 1.5)."};
  if (win >= 0.6) return {"partial", figures + ": some operator identity carries to an unseen task (win >= 0.6)."};
  if (win >= 0.45) return {"weak", figures + ": inconclusive across tasks (win within 0.45-0.6), as the paper finds (~0.57, ratio ~1)."};
  return {"opposite", figures + ": a wrong operator's habit ranks the held-out task's pasts better (win < 0.45)."};
}

Outcome CrossTaskHabitOutcome(const nlohmann::json& report) {
  return CrossTaskHabitOutcome(internal::FieldsFromJson<CrossTaskFigures>(report));
}

Outcome CrossTaskPhysicsOutcome(const CrossTaskFigures& m) {
  const double ratio = m.physics_mse_ratio, feasible = m.gt_feasible_held_out;
  const bool close = ratio <= 1.5, calibrated = feasible >= 0.9;
  const std::string figures = "f trained without the task has " + Figure(ratio) + "x the MSE of f trained with it, and " +
                              Figure(feasible) + " of the task's true transitions fall inside its 99% feasible set (with it: " +
                              Figure(m.gt_feasible_in_task) + ")";
  if (close && calibrated) return {"strong", figures + ": the learned physics carries across tasks (ratio <= 1.5, gt_feasible >= 0.9)."};
  if (close || calibrated) {
    return {"partial", figures + ": the learned physics carries only in part (one of ratio <= 1.5, gt_feasible >= 0.9)."};
  }
  if (ratio > 3.0 && feasible < 0.7) {
    return {"opposite", figures + ": a learned f knows only the states it saw (ratio > 3, gt_feasible < 0.7); scoring "
                                  "an unseen task with it misleads, and the calibration guard warns."};
  }
  return {"weak", figures + ": neither carries nor clearly fails (ratio <= 3 or gt_feasible >= 0.7)."};
}

Outcome CrossTaskPhysicsOutcome(const nlohmann::json& report) {
  return CrossTaskPhysicsOutcome(internal::FieldsFromJson<CrossTaskFigures>(report));
}

MatchedStateFigures ReadMatchedStates(const SeededRuns<MatchedStateRun>& study) {
  return {study.Mean(&MatchedStateRun::s_over_h), study.Mean(&MatchedStateRun::excess_s_over_h),
          study.Mean(&MatchedStateRun::accuracy), study.Mean(&MatchedStateRun::excess_accuracy)};
}

Outcome MatchedStateOutcome(const MatchedStateFigures& f) {
  if (std::isnan(f.excess_s_over_h)) {
    return {"weak", "at matched states S / H is " + Figure(f.s_over_h) +
                        ", but no permutation of the null matched anything: there is nothing to read it against."};
  }
  const double ratio = f.excess_s_over_h, accuracy = f.excess_accuracy;
  const bool spread = ratio >= 1.2, named = accuracy >= 0.1;
  const std::string figures = "at matched states S / H is " + Figure(f.s_over_h) + ", " + Figure(ratio) +
                              "x its null (operators permuted within tasks), and the action names the operator " +
                              Figure(f.accuracy) + " of the time, " + Figure(accuracy, 2) +
                              " above a random neighbour's label";
  if (spread && named) return {"strong", figures + ": operator information survives matching (>= 1.2x, >= 0.1), as the paper's S >~ H."};
  if (spread || named) return {"partial", figures + ": some operator information survives matching (one of >= 1.2x, >= 0.1)."};
  if (ratio < 1.0 / 1.2 && accuracy < -0.1) return {"opposite", figures + ": below the null on both."};
  return {"weak", figures + ": matching leaves about nothing of the operator beyond the null."};
}

Outcome MatchedStateOutcome(const nlohmann::json& report) {
  return MatchedStateOutcome(internal::FieldsFromJson<MatchedStateFigures>(report));
}

StackClosedLoopFigures ReadStackClosedLoop(const StackClosedLoopStudy& study) {
  const auto mean_success = [&study](const char* variant, const std::string& regime) {
    return study.Mean([=](const StackClosedLoopRun& r) {
      const auto v = r.regimes.find(variant);
      if (v == r.regimes.end() || !v->second.contains(regime)) return std::nan("");
      return v->second.at(regime).success_rate;
    });
  };
  const auto wins = [&study](const char* variant) {
    int n = 0;
    for (const StackClosedLoopRun& r : study.runs) {
      if (!r.freeze_beats_scratch) continue;
      const auto w = r.freeze_beats_scratch->find(variant);
      n += w == r.freeze_beats_scratch->end() ? 0 : w->second;
    }
    return n;
  };
  using models::AdaptationRegime;
  const std::string freeze = models::ToString(AdaptationRegime::kFreeze);
  const std::string scratch = models::ToString(AdaptationRegime::kScratch);
  const char* clean = ClosedLoopVariant(false);
  const char* ax2 = ClosedLoopVariant(true);
  StackClosedLoopFigures f;
  f.seeds = static_cast<int>(study.runs.size());
  f.freeze = mean_success(clean, freeze);
  f.scratch = mean_success(clean, scratch);
  f.freeze_ax2 = mean_success(ax2, freeze);
  f.scratch_ax2 = mean_success(ax2, scratch);
  f.wins = wins(clean);
  f.wins_ax2 = wins(ax2);
  const double clone = mean_success(clean, models::ToString(AdaptationRegime::kClone));
  if (!std::isnan(clone)) f.clone = clone;
  return f;
}

Outcome StackClosedLoopOutcome(const StackClosedLoopFigures& f) {
  const std::string figures = "freeze + g stacks in " + Figure(f.freeze) + " of the episodes, scratch in " +
                              Figure(f.scratch) + ", freeze ahead on " + std::to_string(f.wins) + " of " +
                              std::to_string(f.seeds) + " seeds";
  if (f.freeze_above_scratch() && f.ahead_on_most_seeds()) {
    return {"strong", figures + ": ahead in the mean and on most seeds."};
  }
  if (f.freeze_above_scratch()) return {"partial", figures + ": ahead in the mean, not on most seeds."};
  return {"weak", figures + ": not ahead in the mean."};
}

HostBoundaryFigures ReadHostBoundary(const HostBoundaryStudy& study) {
  const auto ratio = [&study](HostController HostBoundaryRun::*c) {
    return study.Mean([c](const HostBoundaryRun& r) { return (r.*c).tracking_ratio; });
  };
  return {ratio(&HostBoundaryRun::clone), ratio(&HostBoundaryRun::freeze_g), ratio(&HostBoundaryRun::planner)};
}

Outcome HostBoundaryOutcome(const HostBoundaryFigures& f) {
  const std::string figures = "scrambling f multiplies the tracking error by " + Figure(f.clone) + " (clone), " +
                              Figure(f.freeze_g) + " (freeze + g) and " + Figure(f.planner) + " (planner)";
  if (f.clone_unchanged() && f.freeze_g_degrades() && f.planner_degrades()) {
    return {"strong", figures + ": the hosts that read f degrade, the one that never reads it does not move."};
  }
  return {"partial", figures + ": not every host that reads f degraded, or cloning moved."};
}

StackKernelChecks CheckStackKernel(const StackKernelStudy& study, int lowest_budget) {
  const std::string n = std::to_string(lowest_budget);
  const auto mse = [&](auto StackKernelRun::*table, const std::string& regime) {
    return study.Mean([&](const StackKernelRun& r) { return (r.*table).at(regime).at(n); });
  };
  const auto spread = [&](double inference::PredictiveSpread::*condition) {
    return study.Mean([&](const StackKernelRun& r) { return r.stack.predictive_spread.*condition; });
  };
  StackKernelChecks c;
  c.mix_ratio = study.Mean([](const StackKernelRun& r) { return r.stack.mix_ratio; });
  c.action_sensitive = c.mix_ratio > 2.0;
  c.branching_ordered = spread(&inference::PredictiveSpread::habit_mixture) >
                            spread(&inference::PredictiveSpread::true_action) &&
                        spread(&inference::PredictiveSpread::true_action) > spread(&inference::PredictiveSpread::idle);
  using models::AdaptationRegime;
  const std::string freeze = models::ToString(AdaptationRegime::kFreeze);
  const std::string finetune = models::ToString(AdaptationRegime::kFinetune);
  const std::string scratch = models::ToString(AdaptationRegime::kScratch);
  const double freeze_mse = mse(&StackKernelRun::one_step_mse, freeze);
  c.freeze_at_most_scratch_lowest_n = freeze_mse <= mse(&StackKernelRun::one_step_mse, scratch);
  c.freeze_at_most_finetune_lowest_n = freeze_mse <= mse(&StackKernelRun::one_step_mse, finetune);
  c.freeze_rollout_at_most_scratch_lowest_n =
      mse(&StackKernelRun::rollout_mse, freeze) <= mse(&StackKernelRun::rollout_mse, scratch);
  return c;
}

HabitDensityFigures ReadHabitDensities(const HabitDensityStudy& study, const std::vector<double>& lambdas) {
  const auto win_rate = [&](size_t d, double lambda) {
    return study.by_density[d].Summary([lambda](const HabitReadout& r) { return r.at(lambda).win_rate; });
  };
  HabitDensityFigures f;
  double best_std = 0.0, second_std = 0.0;
  for (size_t d = 0; d < study.densities.size(); ++d) {
    const std::string name = models::ToString(study.densities[d]);
    const MeanAndStd at_one = win_rate(d, 1.0);
    const double spread = std::isnan(at_one.std) ? 0.0 : at_one.std;
    if (at_one.mean > f.best_rate) {
      f.second_rate = f.best_rate, second_std = best_std;
      f.best_density = name, f.best_rate = at_one.mean, best_std = spread;
    } else if (at_one.mean > f.second_rate) {
      f.second_rate = at_one.mean, second_std = spread;
    }
    double top = -1.0;
    for (const double lambda : lambdas) {
      const double w = win_rate(d, lambda).mean;
      if (!std::isnan(w) && w > top) top = w, f.best_lambda[name] = lambda;
    }
  }
  f.clear = f.second_rate >= 0.0 && f.best_rate - f.second_rate > best_std + second_std;
  return f;
}

namespace {

std::string F(const nlohmann::json& r, const char* pointer, int digits = 3) { return Figure(At(r, Ptr(pointer)), digits); }

}  // namespace

PixelNuisanceFigures ReadPixelNuisance(const SeededRuns<PixelNuisanceRun>& study) {
  PixelNuisanceFigures f;
  f.appearance_sensitivity = study.Mean([](const PixelNuisanceRun& r) { return r.sensitivity.appearance; });
  f.wrong_action_sensitivity = study.Mean([](const PixelNuisanceRun& r) { return r.sensitivity.wrong_action; });
  f.appearance_moves_prediction_less_than_wrong_action = f.appearance_sensitivity < f.wrong_action_sensitivity;
  f.wrong_action_above_one = study.Mean([](const PixelNuisanceRun& r) { return r.ratios.wrong_action; }) > 1.0;
  return f;
}

Outcome PixelNuisanceOutcome(const PixelNuisanceFigures& f) {
  const std::string figures = "a new c moves the prediction " + Figure(f.appearance_sensitivity) +
                              " of the clean error, wrong actions " + Figure(f.wrong_action_sensitivity);
  if (f.appearance_sensitivity < 0.25 * f.wrong_action_sensitivity) {
    return {"strong", figures + ": less than a quarter as much."};
  }
  if (f.appearance_moves_prediction_less_than_wrong_action) return {"partial", figures + ": less, not by 4x."};
  return {"weak", figures + ": as much or more."};
}

PixelBaselineFigures ReadPixelBaselines(const SeededRuns<PixelNuisanceRun>& study) {
  if (study.runs.empty() || !study.runs.front().baselines) {
    hpn::internal::ThrowInvalidArgument("ReadPixelBaselines", "study", "trained no baselines.");
  }
  const auto baseline = [&](const char* name, const auto& figure) {
    return study.Mean([&](const PixelNuisanceRun& r) { return figure(r.baselines->at(name)); });
  };
  const double own_wrong = study.Mean([](const PixelNuisanceRun& r) { return r.ratios.wrong_action; });
  const double own_share = study.Mean([](const PixelNuisanceRun& r) { return r.encoder_appearance_share; });
  return {baseline("latent_only", [](const BaselineReadout& b) { return b.ratios.wrong_action; }) < own_wrong,
          baseline("entangled", [](const BaselineReadout& b) { return b.encoder_appearance_share; }) > own_share};
}

AppearanceCurveFigures ReadAppearanceCurve(const SeededRuns<PixelNuisanceRun>& study) {
  if (study.runs.empty() || !study.runs.front().appearance_curve || study.runs.front().appearance_curve->empty()) {
    hpn::internal::ThrowInvalidArgument("ReadAppearanceCurve", "study", "has no appearance curve.");
  }
  const std::vector<double> weights = study.runs.front().AppearanceWeights();
  struct Point {
    double weight, share, mse, wrong, second;
  };
  const auto at = [&](double weight) {
    const std::string key = AppearanceCurveKey(weight);
    const auto mean = [&](const auto& figure) {
      return study.Mean([&](const PixelNuisanceRun& r) { return figure(r.appearance_curve->at(key)); });
    };
    return Point{weight, mean([](const AppearanceCurvePoint& p) { return p.encoder_appearance_share; }),
                 mean([](const AppearanceCurvePoint& p) { return p.next_joint_mse_clean; }),
                 mean([](const AppearanceCurvePoint& p) { return p.ratios.wrong_action; }),
                 mean([](const AppearanceCurvePoint& p) { return p.ratios.second_camera; })};
  };
  const Point zero = at(weights.front());
  Point best = zero;
  for (const double w : weights) {
    const Point p = at(w);
    // A collapsed encoder has no share (NaN): it never counts as the best.
    if (!std::isnan(p.share) && p.mse <= 1.25 * zero.mse && p.share < best.share) best = p;
  }
  AppearanceCurveFigures f;
  f.best_weight = best.weight;
  if (!std::isnan(zero.share)) f.share_at_zero = zero.share;
  if (!std::isnan(best.share)) f.share_at_best = best.share;
  f.wrong_action_at_best_over_at_zero = best.wrong / zero.wrong;
  f.second_camera_at_best_over_at_zero = best.second / zero.second;
  f.mse_clean_at_best_over_at_zero = best.mse / zero.mse;
  return f;
}

const std::vector<LadderReadout>& LadderReadouts() {
  static const std::vector<LadderReadout> readouts = {
      {"interventions", "shuffle ratio of f", "~10-1352x", "strong", false,
       [](const nlohmann::json& r) { return F(r, "/ratios/shuffle") + "x"; }, ShuffleRatioOutcome},
      {"interventions", "swap_user / shuffle", "~1", "strong", false,
       [](const nlohmann::json& r) { return F(r, "/outcome/swap_user_over_shuffle", 2); }, SwapUserOutcome},
      {"multistep", "ratio at H = 1 / 5 / 10", "1.9 / 7.3 / 13.7", "", false,
       [](const nlohmann::json& r) {
         const auto m = internal::FieldsFromJson<MultistepOutcomeFigures>(r);
         return Figure(m.h1) + " / " + Figure(m.h5) + " / " + Figure(m.h10);
       },
       MultistepOutcome},
      {"louo", "pooled others / self; single other / self", "0.38x; ~3.9x", "strong", false,
       [](const nlohmann::json& r) {
         const auto m = internal::FieldsFromJson<LouoOutcomeFigures>(r);
         return Figure(m.pooled_others, 2) + "x; " + Figure(m.single_other, 2) + "x";
       },
       LouoOutcome},
      {"cross_task", "habit: win rate held out; MSE ratio", "~0.57; ~1.0x", "weak", false,
       [](const nlohmann::json& r) {
         const auto m = internal::FieldsFromJson<CrossTaskFigures>(r);
         return Figure(m.win_rate_held_out) + "; " + Figure(m.habit_mse_ratio, 2) + "x";
       },
       CrossTaskHabitOutcome},
      {"cross_task", "physics: f's MSE ratio; gt_feasible held out", "-", "", false,
       [](const nlohmann::json& r) {
         const auto m = internal::FieldsFromJson<CrossTaskFigures>(r);
         return Figure(m.physics_mse_ratio) + "x; " + Figure(m.gt_feasible_held_out);
       },
       CrossTaskPhysicsOutcome},
      // The paper's "weak" rates its combined cross-task / matched-state row (the cross-task
      // test, inconclusive); its matched-state finding, S >~ H, is the expected direction here.
      {"matched_state", "S / H over its null; 1-NN accuracy - own share", "S >~ H", "", false,
       [](const nlohmann::json& r) {
         const auto m = internal::FieldsFromJson<MatchedStateFigures>(r);
         return Figure(m.excess_s_over_h) + "x; " + (m.excess_accuracy >= 0 ? "+" : "") + Figure(m.excess_accuracy, 2);
       },
       MatchedStateOutcome},
      {"fingerprint", "accuracy vs majority; scramble", "0.52 vs 0.25; 0.21", "strong", false,
       [](const nlohmann::json& r) {
         const auto m = internal::FieldsFromJson<FingerprintFigures>(r);
         return Figure(m.accuracy) + " vs " + Figure(m.majority) + "; " + Figure(m.scramble);
       },
       FingerprintOutcome},
      // Like for like: the win rate and the habit-specific lift, not the mass lift (which
      // the candidates' radius sets; see the reverse_scoring notebook's sweep).
      {"reverse_scoring", "win rate; habit-specific lift (s = 1)", "0.649 +/- 0.015; -", "", false,
       [](const nlohmann::json& r) { return F(r, "/sweep/1/win_rate") + "; " + F(r, "/sweep/1/habit_specific_lift", 2); },
       ReverseScoringOutcome},
      {"low_shot_adaptation", "scratch / freeze at the lowest N", "freeze <= scratch", "strong", false,
       [](const nlohmann::json& r) { return Figure(OutcomeOf<LowShotFigures>(r).freeze_gain_at_lowest_n) + "x"; },
       LowShotOutcome},
      {"corrupted_adaptation", "finetune / freeze clean-physics MSE (smallest)", "~150x", "strong", false,
       [](const nlohmann::json& r) { return Figure(OutcomeOf<CorruptedAdaptationFigures>(r).smallest_ratio) + "x"; },
       CorruptedAdaptationOutcome},
      {"command_interface", "coarse u: freeze + g over f* with true actions", "worse with a coarser u", "", false,
       [](const nlohmann::json& r) { return Figure(OutcomeOf<CommandInterfaceFigures>(r).coarse_over_physics) + "x"; },
       CommandInterfaceOutcome},
      {"hinge_sweep", "moderate keeps; over-hard loses gain, keeps ratio", "yes; yes, yes", "", false,
       [](const nlohmann::json& r) {
         const auto m = OutcomeOf<HingeSweepFigures>(r);
         return YesNo(m.moderate_keeps_ratio_and_gain) + "; " + YesNo(m.over_hard_loses_gain) + ", " +
                YesNo(m.over_hard_keeps_ratio);
       },
       HingeSweepOutcome},
      {"flow_toys", "W2 and NFE, OT-CFM vs I-CFM", "OT-CFM lower W2, fewer NFE", "", true,
       [](const nlohmann::json& r) {
         return F(r, "/w2/otcfm") + " vs " + F(r, "/w2/icfm") + "; " + F(r, "/nfe/otcfm") + " vs " + F(r, "/nfe/icfm");
       },
       FlowToysOutcome},
      {"flow_physics", "CFM loss ratio, shuffled / true actions", "~60x", "", false,
       [](const nlohmann::json& r) { return F(r, "/ratios/cfm_shuffle") + "x"; }, FlowPhysicsShuffleOutcome},
      {"flow_physics", "freeze + g better than scratch (next state; log-density)", "freeze better at low N", "", false,
       [](const nlohmann::json& r) {
         const auto m = OutcomeOf<FlowAdaptationFigures>(r);
         const std::string n = std::to_string(m.budgets);
         return std::to_string(m.freeze_better_next_state_at) + "/" + n + "; " +
                std::to_string(m.freeze_better_log_density_at) + "/" + n;
       },
       FlowPhysicsAdaptationOutcome},
  };
  return readouts;
}

}  // namespace hpn::studies
