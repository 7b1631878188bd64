// hpn/studies/outcomes.h: the outcome of each readout (strong / partial / weak /
// opposite), defined once: a study's notebook and the ladder read the same rule.
//
//   strong    the effect the paper expects, clearly
//   partial   the expected direction, but small or not on every part of the readout
//   weak      inconclusive: no clear effect either way
//   opposite  a clear effect against the expected direction
//
// Each rule takes the study's report (its mean figures at the top level, the notebook's
// "outcome" figures beside them) and returns the level with one sentence saying why,
// with the thresholds in it. LadderReadouts() lists every rung of the ladder: its study,
// what it reads, the paper's figure and outcome, and its rule.
#ifndef HPN_STUDIES_OUTCOMES_H_
#define HPN_STUDIES_OUTCOMES_H_

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/fingerprint.h"
#include "hpn/inference/multistep.h"
#include "hpn/internal/json_fields.h"
#include "hpn/studies/adaptation_studies.h"
#include "hpn/studies/cross_task_study.h"
#include "hpn/studies/flow_studies.h"
#include "hpn/studies/habit_density_study.h"
#include "hpn/studies/host_boundary_study.h"
#include "hpn/studies/matched_state_study.h"
#include "hpn/studies/pixel_studies.h"
#include "hpn/studies/scoring_intervals.h"
#include "hpn/studies/stack_studies.h"

namespace hpn::studies {

struct Outcome {
  std::string level;   // strong, partial, weak or opposite
  std::string reason;  // one sentence, with the figures and thresholds
};

// interventions, ratios.shuffle (the mean over seeds): strong > 10x, partial > 1.1x, weak
// 0.9-1.1x, opposite < 0.9x.
Outcome ShuffleRatioOutcome(double shuffle_ratio);
Outcome ShuffleRatioOutcome(const nlohmann::json& report);
// interventions, outcome.swap_user_over_shuffle (the two mean ratios'; paper ~1): strong
// within 1.5x of 1, partial within 5x, weak otherwise.
Outcome SwapUserOutcome(double swap_user_over_shuffle);
Outcome SwapUserOutcome(const nlohmann::json& report);
// multistep, ratios.{1,5,10}: strong when the ratio is above 1.1 at H = 1 and grows with
// H, partial when it is above 1.1 at H = 10, weak otherwise; on the means over seeds.
struct MultistepOutcomeFigures {
  double h1 = 0.0, h5 = 0.0, h10 = 0.0;  // the mean ratio at H = 1, 5, 10

  bool grows_with_horizon() const { return h1 < h5 && h5 < h10; }
  static constexpr auto Fields() {  // as the report's top level holds them
    using hpn::internal::JsonField;
    using F = MultistepOutcomeFigures;
    return std::tuple{JsonField{"ratios/1", &F::h1}, JsonField{"ratios/5", &F::h5}, JsonField{"ratios/10", &F::h10}};
  }
};
// Throws std::invalid_argument unless the study ran H = 1, 5 and 10.
MultistepOutcomeFigures ReadMultistep(const SeededRuns<inference::MultistepFigures>& study);
Outcome MultistepOutcome(const MultistepOutcomeFigures& figures);
Outcome MultistepOutcome(const nlohmann::json& report);  // its top-level means
// louo, ratios (the means over seeds): strong when pooled others < 1 < single other,
// partial when only pooled others < 1, weak otherwise.
struct LouoOutcomeFigures {
  double pooled_others = 0.0, single_other = 0.0;  // MSE / MSE_self

  bool pooled_others_below_self() const { return pooled_others < 1.0; }
  bool single_other_above_self() const { return single_other > 1.0; }
  static constexpr auto Fields() {  // as the report's top level holds them
    using hpn::internal::JsonField;
    using F = LouoOutcomeFigures;
    return std::tuple{JsonField{"ratios/pooled_others", &F::pooled_others},
                      JsonField{"ratios/single_other", &F::single_other}};
  }
};
Outcome LouoOutcome(const LouoOutcomeFigures& figures);
Outcome LouoOutcome(const nlohmann::json& report);  // its top-level means
// fingerprint: strong when accuracy > majority and scramble < majority, partial when
// only accuracy > majority, weak otherwise; on the means over seeds.
struct FingerprintFigures {
  double accuracy = 0.0, majority = 0.0, scramble = 0.0;

  bool above_majority() const { return accuracy > majority; }
  bool scramble_below_majority() const { return scramble < majority; }
  static constexpr auto Fields() {  // as the report's top level holds them
    using hpn::internal::JsonField;
    using F = FingerprintFigures;
    return std::tuple{JsonField{"accuracy", &F::accuracy}, JsonField{"majority", &F::majority},
                      JsonField{"scramble", &F::scramble}};
  }
};
FingerprintFigures ReadFingerprint(const SeededRuns<inference::FingerprintResult>& study);
Outcome FingerprintOutcome(const FingerprintFigures& figures);
Outcome FingerprintOutcome(const nlohmann::json& report);  // its top-level means
// reverse_scoring at s = 1: strong when the win rate's interval is above 1/2 and the
// habit-specific lift's above 0, partial when only the win rate's, opposite when the win
// rate's interval is below 1/2, weak otherwise. The tests read the intervals:
struct ReverseScoringChecks {
  bool win_rate_above_half = false;
  bool win_rate_below_half = false;
  bool habit_specific_lift_above_zero = false;
};
ReverseScoringChecks CheckReverseScoring(const ScoringIntervalSet& intervals);
// The rule on a scoring's means and intervals (the notebook's typed runs at s = 1)...
Outcome ReverseScoringOutcome(double win_rate, double habit_specific_lift, const ScoringIntervalSet& intervals);
// ... and on a saved ambiguity-sweep report (its sweep["1"]).
Outcome ReverseScoringOutcome(const nlohmann::json& report);
// low_shot_adaptation, outcome.freeze_gain_at_lowest_n (scratch / freeze MSE): strong >
// 1.5, partial >= 1, opposite < 2/3, weak otherwise. The figures a rule reads are its
// notebook's "outcome" (their field table), computed from the typed study by Read...; the
// report overload reads them back from a saved report's "outcome".
struct LowShotFigures {
  double freeze_gain_at_lowest_n = 0.0;
  bool freeze_at_most_scratch_low_n = false;
  bool freeze_at_most_scratch_high_n = false;  // at the highest N

  HPN_JSON_FIELDS(LowShotFigures, freeze_gain_at_lowest_n, freeze_at_most_scratch_low_n, freeze_at_most_scratch_high_n)
};
LowShotFigures ReadLowShot(const LowShotStudy& study);  // freeze and scratch, held-out MSE
Outcome LowShotOutcome(const LowShotFigures& figures);
Outcome LowShotOutcome(const nlohmann::json& report);

// corrupted_adaptation, outcome.smallest_ratio (finetune / freeze clean-physics MSE over
// the budgets): strong > 10, partial > 1, opposite < 1/1.5, weak otherwise.
struct CorruptedAdaptationFigures {
  bool freeze_cleaner_at_every_n = false;
  double smallest_ratio = 0.0;

  HPN_JSON_FIELDS(CorruptedAdaptationFigures, freeze_cleaner_at_every_n, smallest_ratio)
};
// finetune / freeze clean-physics MSE at each budget, in the study's order.
std::vector<double> FinetuneOverFreeze(const LowShotStudy& study);
CorruptedAdaptationFigures ReadCorruptedAdaptation(const LowShotStudy& study);
Outcome CorruptedAdaptationOutcome(const CorruptedAdaptationFigures& figures);
Outcome CorruptedAdaptationOutcome(const nlohmann::json& report);

// command_interface: strong when coarser u is worse and coarse > 3x f* with true actions,
// partial when only the order holds, weak otherwise.
struct CommandInterfaceFigures {
  bool coarser_is_worse = false;      // oracle <= mid <= coarse held-out MSE
  double coarse_over_physics = 0.0;   // coarse's over f* with the true actions

  HPN_JSON_FIELDS(CommandInterfaceFigures, coarser_is_worse, coarse_over_physics)
};
CommandInterfaceFigures ReadCommandInterface(const CommandInterfaceStudy& study);
Outcome CommandInterfaceOutcome(const CommandInterfaceFigures& figures);
Outcome CommandInterfaceOutcome(const nlohmann::json& report);

// hinge_sweep, on settings run in the order off, moderate, over-hard: the moderate hinge
// keeps at least half the shuffle ratio and 0.8 of the freeze gain of off; the over-hard
// one has a lower gain than moderate but at least half of off's ratio. strong when all
// three checks hold, partial when two do, weak otherwise.
struct HingeSweepFigures {
  bool moderate_keeps_ratio_and_gain = false;
  bool over_hard_loses_gain = false;
  bool over_hard_keeps_ratio = false;

  HPN_JSON_FIELDS(HingeSweepFigures, moderate_keeps_ratio_and_gain, over_hard_loses_gain, over_hard_keeps_ratio)
};
// Throws std::invalid_argument unless the sweep ran exactly three settings.
HingeSweepFigures ReadHingeSweep(const HingeSweep& sweep);
Outcome HingeSweepOutcome(const HingeSweepFigures& figures);
Outcome HingeSweepOutcome(const nlohmann::json& report);
// flow_toys, on the means over seeds: strong when OT-CFM has W2 <= I-CFM's and fewer
// NFE, partial when one holds.
struct FlowToysFigures {
  bool otcfm_w2_at_most_icfm = false;
  bool otcfm_fewer_nfe = false;

  HPN_JSON_FIELDS(FlowToysFigures, otcfm_w2_at_most_icfm, otcfm_fewer_nfe)
};
FlowToysFigures ReadFlowToys(const FlowToyStudy& icfm, const FlowToyStudy& otcfm);
Outcome FlowToysOutcome(const FlowToysFigures& figures);
Outcome FlowToysOutcome(const nlohmann::json& report);
// flow_physics, ratios.cfm_shuffle (the mean over seeds): strong > 10x, partial > 1.1x,
// weak 0.9-1.1x, opposite < 0.9x.
Outcome FlowPhysicsShuffleOutcome(double cfm_shuffle_ratio);
Outcome FlowPhysicsShuffleOutcome(const nlohmann::json& report);
// flow_physics, freeze + g against scratch at each budget, on the means over seeds:
// strong when better in next state and log-density at all, partial when in one of them
// at all, weak otherwise.
struct FlowAdaptationFigures {
  int freeze_better_next_state_at = 0;    // budgets where freeze + g's next-state MSE is lower
  int freeze_better_log_density_at = 0;   // budgets where its held-out log-density is higher
  int budgets = 0;

  HPN_JSON_FIELDS(FlowAdaptationFigures, freeze_better_next_state_at, freeze_better_log_density_at, budgets)
};
FlowAdaptationFigures ReadFlowAdaptation(const SeededRuns<FlowAdaptationRun>& study, const std::vector<int>& budgets);
Outcome FlowPhysicsAdaptationOutcome(const FlowAdaptationFigures& figures);
Outcome FlowPhysicsAdaptationOutcome(const nlohmann::json& report);
// cross_task, habits: does an operator's habit carry to a task it never saw? strong: the
// held-out win rate >= 0.65 with a habit MSE ratio <= 1.5; partial: win rate >= 0.6;
// weak: 0.45-0.6 (the paper's ~0.57 with a ratio near 1 is "weak"); opposite: < 0.45.
// On the means over seeds of the runs' means over tasks (a report's top level):
Outcome CrossTaskHabitOutcome(const CrossTaskFigures& means);
Outcome CrossTaskHabitOutcome(const nlohmann::json& report);
// cross_task, physics: does a learned f carry to a task it never saw, as the SCM's shared
// f says? strong: MSE ratio <= 1.5 and gt_feasible_held_out >= 0.9; partial: one of the
// two; opposite: ratio > 3 and gt_feasible_held_out < 0.7 (it clearly does not); weak
// otherwise.
Outcome CrossTaskPhysicsOutcome(const CrossTaskFigures& means);
Outcome CrossTaskPhysicsOutcome(const nlohmann::json& report);
CrossTaskFigures ReadCrossTask(const SeededRuns<CrossTaskRun>& study);
// matched_state: does operator information survive matching on (z, u), as the paper's
// S >~ H says? Read against the permutation null (matched_state_study.h): strong when
// excess_s_over_h >= 1.2 and excess_accuracy >= 0.1, partial when one of the two holds,
// opposite when S / H is below its null by 1.2x and the accuracy below the own
// operator's share by 0.1, weak otherwise (matching leaves about nothing of the operator,
// or the null matched nothing: excess_s_over_h NaN). On the means over seeds:
struct MatchedStateFigures {
  double s_over_h = 0.0, excess_s_over_h = 0.0, accuracy = 0.0, excess_accuracy = 0.0;

  HPN_JSON_FIELDS(MatchedStateFigures, s_over_h, excess_s_over_h, accuracy, excess_accuracy)
};
MatchedStateFigures ReadMatchedStates(const SeededRuns<MatchedStateRun>& study);
Outcome MatchedStateOutcome(const MatchedStateFigures& figures);
Outcome MatchedStateOutcome(const nlohmann::json& report);  // its top-level means

// stack_closed_loop, with clean demonstrations: strong when freeze + g's mean success is
// above scratch's and it stacks more often on more than half the seeds, partial when only
// the mean is above, weak otherwise. The figures it reads (NaN, 0 or none where the study
// ran no such variant or regime):
struct StackClosedLoopFigures {
  int seeds = 0;
  double freeze = 0.0, scratch = 0.0;          // mean success, clean demos
  double freeze_ax2 = 0.0, scratch_ax2 = 0.0;  // with a x 2 demos
  int wins = 0, wins_ax2 = 0;                  // seeds where freeze + g stacked more often
  std::optional<double> clone;                 // behaviour cloning's mean success, clean

  bool freeze_above_scratch() const { return freeze > scratch; }
  bool freeze_above_scratch_ax2() const { return freeze_ax2 > scratch_ax2; }
  bool ahead_on_most_seeds() const { return wins * 2 > seeds; }
  bool freeze_above_clone() const { return clone && freeze > *clone; }
};
StackClosedLoopFigures ReadStackClosedLoop(const StackClosedLoopStudy& study);
Outcome StackClosedLoopOutcome(const StackClosedLoopFigures& figures);

// host_boundary, on the mean tracking ratios (scrambled / intact f): strong when cloning's
// is exactly 1 (it never reads f) and freeze + g's and the planner's are above 1, partial
// otherwise.
struct HostBoundaryFigures {
  double clone = 0.0, freeze_g = 0.0, planner = 0.0;  // mean tracking ratios

  bool clone_unchanged() const { return clone == 1.0; }
  bool freeze_g_degrades() const { return freeze_g > 1.0; }
  bool planner_degrades() const { return planner > 1.0; }
};
HostBoundaryFigures ReadHostBoundary(const HostBoundaryStudy& study);
Outcome HostBoundaryOutcome(const HostBoundaryFigures& figures);

// stack_kernel's checks, on the means over seeds: f reads the action (mix / true above
// 2x), its predictive spread is ordered as the paper's (habit mixture > true action + noise
// > idle), and at the lowest budget freeze + g's error is at most scratch's (one step and
// rollout) and finetune's (one step).
struct StackKernelChecks {
  double mix_ratio = 0.0;
  bool action_sensitive = false;
  bool branching_ordered = false;
  bool freeze_at_most_scratch_lowest_n = false;
  bool freeze_at_most_finetune_lowest_n = false;
  bool freeze_rollout_at_most_scratch_lowest_n = false;
};
StackKernelChecks CheckStackKernel(const StackKernelStudy& study, int lowest_budget);

// habit_densities, on the mean win rates: the density with the highest at lambda = 1,
// whether its gap to the next exceeds the two stds together (else the seeds do not
// separate them), and the lambda at which each density's win rate peaks.
struct HabitDensityFigures {
  std::string best_density;
  double best_rate = -1.0;
  double second_rate = -1.0;  // -1 with one density
  bool clear = false;
  std::map<std::string, double> best_lambda;  // by density
};
HabitDensityFigures ReadHabitDensities(const HabitDensityStudy& study, const std::vector<double>& lambdas);

// pixel_nuisance, on the means over seeds: strong when a new c moves the prediction less
// than a quarter as much as wrong actions do (sensitivity.appearance < 0.25
// sensitivity.wrong_action), partial when less, weak otherwise.
inline constexpr const char* kPixelNuisanceRule =
    "strong: sensitivity.appearance < 0.25 sensitivity.wrong_action; partial: < it; weak: otherwise";
struct PixelNuisanceFigures {
  double appearance_sensitivity = 0.0, wrong_action_sensitivity = 0.0;  // the means (not in the table)
  bool appearance_moves_prediction_less_than_wrong_action = false;
  bool wrong_action_above_one = false;  // ratios.wrong_action's mean

  HPN_JSON_FIELDS(PixelNuisanceFigures, appearance_moves_prediction_less_than_wrong_action, wrong_action_above_one)
};
PixelNuisanceFigures ReadPixelNuisance(const SeededRuns<PixelNuisanceRun>& study);
Outcome PixelNuisanceOutcome(const PixelNuisanceFigures& figures);

// pixel_nuisance's baselines against the joint-primary model, on the means: the paper's
// latent-consistency-only collapse (a lower wrong-action ratio) and the entangled
// predictor's appearance (a larger encoder appearance share). Throws std::invalid_argument
// for a study without baselines.
struct PixelBaselineFigures {
  bool latent_only_less_action_sensitive = false;
  bool entangled_more_appearance_sensitive = false;

  HPN_JSON_FIELDS(PixelBaselineFigures, latent_only_less_action_sensitive, entangled_more_appearance_sensitive)
};
PixelBaselineFigures ReadPixelBaselines(const SeededRuns<PixelNuisanceRun>& study);

// pixel_nuisance's appearance curve, on the means over seeds: the best weight (the rule
// below) and its figures over w = 0's (the curve's smallest weight). Throws
// std::invalid_argument for a study without a curve.
inline constexpr const char* kBestAppearanceWeightRule =
    "best: the lowest encoder_appearance_share among weights whose clean next-joint MSE is within 1.25x of w = 0's";
struct AppearanceCurveFigures {
  double best_weight = 0.0;
  std::optional<double> share_at_zero, share_at_best;  // none for a collapsed encoder
  double wrong_action_at_best_over_at_zero = 0.0, second_camera_at_best_over_at_zero = 0.0;
  double mse_clean_at_best_over_at_zero = 0.0;

  HPN_JSON_FIELDS(AppearanceCurveFigures,
                  best_weight, share_at_zero, share_at_best, wrong_action_at_best_over_at_zero,
                  second_camera_at_best_over_at_zero, mse_clean_at_best_over_at_zero)
};
AppearanceCurveFigures ReadAppearanceCurve(const SeededRuns<PixelNuisanceRun>& study);

// One rung of the ladder.
struct LadderReadout {
  std::string study;          // the notebook whose report it reads
  std::string readout;        // what the figure is
  std::string paper;          // the paper's figure ("-" where it reports none)
  std::string paper_outcome;  // the paper's level, "" where its summary does not rate it
  bool world_free = false;    // the study draws no arm7 world (the same on every world)
  std::string (*figure)(const nlohmann::json& report);
  Outcome (*rule)(const nlohmann::json& report);
};
const std::vector<LadderReadout>& LadderReadouts();

}  // namespace hpn::studies

#endif  // HPN_STUDIES_OUTCOMES_H_
