// The outcome rules of hpn/studies/outcomes.h: each level at its thresholds, and every
// ladder rung reading a report shaped as its study writes it.
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hpn/studies/outcomes.h"

namespace hpn::studies {
namespace {

nlohmann::json Shuffle(double ratio) { return {{"ratios", {{"shuffle", ratio}}}}; }

TEST(Outcomes, RatioLevelsFollowTheirThresholds) {
  EXPECT_EQ(ShuffleRatioOutcome(Shuffle(1083)).level, "strong");
  EXPECT_EQ(ShuffleRatioOutcome(Shuffle(12.3)).level, "strong");
  EXPECT_EQ(ShuffleRatioOutcome(Shuffle(3)).level, "partial");
  EXPECT_EQ(ShuffleRatioOutcome(Shuffle(1.0)).level, "weak");
  EXPECT_EQ(ShuffleRatioOutcome(Shuffle(0.5)).level, "opposite");
  EXPECT_NE(ShuffleRatioOutcome(Shuffle(3)).reason.find("3x"), std::string::npos);
}

TEST(Outcomes, MultistepGrowsOrOnlyStaysAbove) {
  const auto report = [](double a, double b, double c) { return nlohmann::json{{"ratios", {{"1", a}, {"5", b}, {"10", c}}}}; };
  EXPECT_EQ(MultistepOutcome(report(1.9, 7.3, 13.7)).level, "strong");
  EXPECT_EQ(MultistepOutcome(report(5, 3, 2)).level, "partial");
  EXPECT_EQ(MultistepOutcome(report(1, 0.9, 0.8)).level, "weak");
}

TEST(Outcomes, CrossTaskAndMatchedStateReadThePapersRegime) {
  // The paper's cross-task figures (win rate ~0.57, ratio ~1) are its "weak".
  CrossTaskFigures paper;
  paper.win_rate_held_out = 0.57;
  paper.win_rate_in_task = 0.6;
  paper.habit_mse_ratio = 1.0;
  EXPECT_EQ(CrossTaskHabitOutcome(paper).level, "weak");
  CrossTaskFigures transfers = paper;
  transfers.win_rate_held_out = 0.7;
  EXPECT_EQ(CrossTaskHabitOutcome(transfers).level, "strong");
  transfers.habit_mse_ratio = 2.0;
  EXPECT_EQ(CrossTaskHabitOutcome(transfers).level, "partial");
  transfers.win_rate_held_out = 0.3;
  EXPECT_EQ(CrossTaskHabitOutcome(transfers).level, "opposite");
  // A saved report's top level, as the cross_task notebook writes it, reads as the same figures.
  const nlohmann::json saved = {{"physics_mse_ratio", 1.2},     {"gt_feasible_held_out", 0.9},
                                {"gt_feasible_in_task", 0.95},  {"habit_mse_ratio", 2.0},
                                {"habit_log_likelihood_ratio", 0.1}, {"win_rate_held_out", 0.3},
                                {"win_rate_in_task", 0.6},      {"tasks", nlohmann::json::array()}};
  EXPECT_EQ(CrossTaskHabitOutcome(saved).level, "opposite");
  EXPECT_EQ(CrossTaskPhysicsOutcome(saved).level, "strong");

  const auto physics = [](double ratio, double held_out) {
    CrossTaskFigures f;
    f.physics_mse_ratio = ratio;
    f.gt_feasible_held_out = held_out;
    f.gt_feasible_in_task = 0.95;
    return f;
  };
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(1.3, 0.93)).level, "strong");
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(2.0, 0.93)).level, "partial");
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(2.0, 0.8)).level, "weak");
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(9.1, 0.46)).level, "opposite");  // the SCM's shared f, clearly not learned

  const auto matched = [](double excess_ratio, double excess_accuracy) {
    return MatchedStateFigures{1.1 * excess_ratio, excess_ratio, 0.5 + excess_accuracy, excess_accuracy};
  };
  EXPECT_EQ(MatchedStateOutcome(matched(2.25, 0.43)).level, "strong");  // the paper's S >~ H
  EXPECT_EQ(MatchedStateOutcome(matched(0.95, 0.2)).level, "partial");
  EXPECT_EQ(MatchedStateOutcome(matched(1.0, 0.0)).level, "weak");
  EXPECT_EQ(MatchedStateOutcome(matched(0.7, -0.2)).level, "opposite");
  EXPECT_EQ(MatchedStateOutcome(nlohmann::json{{"s_over_h", 0.77}, {"excess_s_over_h", 0.7}, {"accuracy", 0.3},
                                               {"excess_accuracy", -0.2}})
                .level,
            "opposite");
  // No permutation of the null matched anything: S / H has no null to be read against.
  EXPECT_EQ(MatchedStateOutcome(nlohmann::json{{"s_over_h", 1.5}, {"excess_s_over_h", nullptr}, {"accuracy", 0.3},
                                               {"excess_accuracy", 0.0}})
                .level,
            "weak");
}

TEST(Outcomes, ReverseScoringReadsItsIntervals) {
  const auto intervals = [](double lo, double hi, double specific_lo) {
    ScoringIntervalSet ci;
    ci.win_rate = Interval{lo, hi};
    ci.habit_specific_lift = Interval{specific_lo, specific_lo + 0.02};
    return ci;
  };
  // The typed rule (the notebook's) and the rule on a saved report (the ladder's) agree.
  const auto both = [&](double lo, double hi, double specific_lo) {
    const ScoringIntervalSet ci = intervals(lo, hi, specific_lo);
    const std::string typed = ReverseScoringOutcome(0.5 * (lo + hi), specific_lo + 0.01, ci).level;
    const nlohmann::json report = {
        {"sweep",
         {{"1", {{"win_rate", 0.5 * (lo + hi)}, {"habit_specific_lift", specific_lo + 0.01}, {"intervals", ci.ToJson()}}}}}};
    EXPECT_EQ(ReverseScoringOutcome(report).level, typed);
    return typed;
  };
  EXPECT_EQ(both(0.8, 0.9, 0.05), "strong");
  EXPECT_EQ(both(0.8, 0.9, -0.05), "partial");
  EXPECT_EQ(both(0.45, 0.55, 0.0), "weak");
  EXPECT_EQ(both(0.3, 0.4, 0.0), "opposite");
  // One operator: no win rate, so neither above nor below 1/2.
  ScoringIntervalSet one_operator;
  EXPECT_FALSE(CheckReverseScoring(one_operator).win_rate_above_half);
  EXPECT_FALSE(CheckReverseScoring(one_operator).win_rate_below_half);
  EXPECT_FALSE(CheckReverseScoring(one_operator).habit_specific_lift_above_zero);
}

TEST(Outcomes, ScoringIntervalsReadBackAsWritten) {
  ScoringIntervalSet ci;
  ci.level = 0.9;
  ci.runs_share_episodes = false;
  ci.num_episodes_resampled = 17;
  ci.mass_lift = {0.1, 0.3};
  ci.win_rate = Interval{0.55, 0.7};
  ci.operator_id_top1 = Interval{0.6, 0.9};
  const ScoringIntervalSet back = ScoringIntervalSet::FromJson(nlohmann::json::parse(ci.ToJson().dump()));
  EXPECT_EQ(back.ToJson(), ci.ToJson());
  EXPECT_FALSE(back.runs_share_episodes);
  EXPECT_FALSE(back.habit_specific_lift.has_value());
  EXPECT_DOUBLE_EQ(back.win_rate->low, 0.55);
}

// A notebook writes its figures as "outcome"; the ladder's rule on the saved report reads
// them back and must agree with the rule on the typed figures.
template <typename Figures>
std::string Agreed(const Figures& f, Outcome (*typed)(const Figures&), Outcome (*saved)(const nlohmann::json&)) {
  const nlohmann::json report = {{"outcome", nlohmann::json::parse(internal::FieldsToJson(f).dump())}};
  const std::string level = typed(f).level;
  EXPECT_EQ(saved(report).level, level);
  return level;
}

TEST(Outcomes, AdaptationRulesFollowTheirThresholds) {
  const auto low_shot = [](double gain) { return Agreed(LowShotFigures{gain, gain >= 1.0, true}, LowShotOutcome, LowShotOutcome); };
  EXPECT_EQ(low_shot(2.0), "strong");
  EXPECT_EQ(low_shot(1.2), "partial");
  EXPECT_EQ(low_shot(0.8), "weak");
  EXPECT_EQ(low_shot(0.5), "opposite");
  const auto corrupted = [](double ratio) {
    return Agreed(CorruptedAdaptationFigures{ratio > 1.0, ratio}, CorruptedAdaptationOutcome, CorruptedAdaptationOutcome);
  };
  EXPECT_EQ(corrupted(150.0), "strong");
  EXPECT_EQ(corrupted(3.0), "partial");
  EXPECT_EQ(corrupted(0.9), "weak");
  EXPECT_EQ(corrupted(0.5), "opposite");
  const auto command = [](bool ordered, double over) {
    return Agreed(CommandInterfaceFigures{ordered, over}, CommandInterfaceOutcome, CommandInterfaceOutcome);
  };
  EXPECT_EQ(command(true, 4.0), "strong");
  EXPECT_EQ(command(true, 2.0), "partial");
  EXPECT_EQ(command(false, 4.0), "weak");
  const auto hinge = [](bool a, bool b, bool c) {
    return Agreed(HingeSweepFigures{a, b, c}, HingeSweepOutcome, HingeSweepOutcome);
  };
  EXPECT_EQ(hinge(true, true, true), "strong");
  EXPECT_EQ(hinge(true, false, true), "partial");
  EXPECT_EQ(hinge(false, false, true), "weak");
  // A saved report whose "outcome" lacks a field of the table is refused, not read as false.
  EXPECT_THROW(LowShotOutcome(nlohmann::json{{"outcome", {{"freeze_gain_at_lowest_n", 2.0}}}}), nlohmann::json::exception);
}

// Typed runs of two seeds, as a study gathers them.
template <typename T>
SeededRuns<T> TwoSeeds(T a, T b) {
  return SeededRunsOf(std::vector<T>{std::move(a), std::move(b)}, {0, 1}, SeedScope::kTraining);
}

AdaptationRuns Errors(double heldout_a, double heldout_b, double clean = 1.0) {
  return TwoSeeds(AdaptationErrors{heldout_a, clean}, AdaptationErrors{heldout_b, clean});
}

TEST(Outcomes, AdaptationFiguresAreReadFromTheTypedStudies) {
  using models::AdaptationRegime;
  LowShotStudy low{{AdaptationRegime::kFreeze, AdaptationRegime::kFinetune, AdaptationRegime::kScratch}, {5, 64}, {}, {}};
  low.cells = {{Errors(1.0, 3.0), Errors(2.0, 2.0)},   // freeze: 2 at N = 5, 2 at 64
               {Errors(4.0, 4.0), Errors(1.0, 1.0)},   // finetune
               {Errors(5.0, 7.0), Errors(1.0, 1.0)}};  // scratch: 6, then 1
  const LowShotFigures f = ReadLowShot(low);
  EXPECT_DOUBLE_EQ(f.freeze_gain_at_lowest_n, 3.0);
  EXPECT_TRUE(f.freeze_at_most_scratch_low_n);
  EXPECT_FALSE(f.freeze_at_most_scratch_high_n);
  EXPECT_THROW(low.at(AdaptationRegime::kClone, 5), std::invalid_argument);

  LowShotStudy corrupted{{AdaptationRegime::kFreeze, AdaptationRegime::kFinetune}, {5, 64}, {}, {}};
  corrupted.cells = {{Errors(0, 0, 1.0), Errors(0, 0, 2.0)}, {Errors(0, 0, 30.0), Errors(0, 0, 5.0)}};
  EXPECT_EQ(FinetuneOverFreeze(corrupted), std::vector<double>({30.0, 2.5}));
  EXPECT_DOUBLE_EQ(ReadCorruptedAdaptation(corrupted).smallest_ratio, 2.5);
  EXPECT_TRUE(ReadCorruptedAdaptation(corrupted).freeze_cleaner_at_every_n);

  CommandInterfaceStudy command;
  command.levels = {models::CommandLevel::kOracle, models::CommandLevel::kMid, models::CommandLevel::kCoarse};
  command.by_level = {Errors(1.0, 1.0, 0.5), Errors(2.0, 2.0, 0.5), Errors(3.0, 3.0, 0.5)};
  EXPECT_TRUE(ReadCommandInterface(command).coarser_is_worse);
  EXPECT_DOUBLE_EQ(ReadCommandInterface(command).coarse_over_physics, 6.0);
  command.by_level[1] = Errors(4.0, 4.0, 0.5);
  EXPECT_FALSE(ReadCommandInterface(command).coarser_is_worse);

  HingeSweep hinge;
  for (const auto& [ratio, gain] : {std::pair{10.0, 2.0}, std::pair{8.0, 1.9}, std::pair{6.0, 1.0}}) {
    hinge.settings.push_back({{}, ratio, TwoSeeds(HingeRun{gain, 1.0}, HingeRun{gain, 1.0})});
  }
  const HingeSweepFigures h = ReadHingeSweep(hinge);
  EXPECT_TRUE(h.moderate_keeps_ratio_and_gain && h.over_hard_loses_gain && h.over_hard_keeps_ratio);
  hinge.settings[2].shuffle_ratio = 4.0;  // below half of off's
  EXPECT_FALSE(ReadHingeSweep(hinge).over_hard_keeps_ratio);
  hinge.settings.pop_back();
  EXPECT_THROW(ReadHingeSweep(hinge), std::invalid_argument);
}

TEST(Outcomes, ClosedLoopFiguresAreReadFromTheTypedStudies) {
  const auto host = [](double clone, double freeze, double planner) {
    HostBoundaryRun r;
    r.clone.tracking_ratio = clone;
    r.freeze_g.tracking_ratio = freeze;
    r.planner.tracking_ratio = planner;
    return r;
  };
  const HostBoundaryFigures b = ReadHostBoundary(TwoSeeds(host(1.0, 2.0, 3.0), host(1.0, 4.0, 1.0)));
  EXPECT_DOUBLE_EQ(b.freeze_g, 3.0);
  EXPECT_DOUBLE_EQ(b.planner, 2.0);
  EXPECT_EQ(HostBoundaryOutcome(b).level, "strong");
  EXPECT_EQ(HostBoundaryOutcome(ReadHostBoundary(TwoSeeds(host(1.0, 2.0, 3.0), host(1.5, 2.0, 3.0)))).level,
            "partial");  // cloning moved: it must not, it never reads f

  const auto run = [](double freeze, double scratch) {
    StackClosedLoopRun r;
    r.regimes["clean"]["freeze"].success_rate = freeze;
    r.regimes["clean"]["scratch"].success_rate = scratch;
    r.freeze_beats_scratch = std::map<std::string, int>{{"clean", freeze > scratch ? 1 : 0}};
    return r;
  };
  const StackClosedLoopFigures f = ReadStackClosedLoop(TwoSeeds(run(0.5, 0.1), run(0.2, 0.3)));
  EXPECT_DOUBLE_EQ(f.freeze, 0.35);
  EXPECT_EQ(f.wins, 1);
  EXPECT_TRUE(std::isnan(f.freeze_ax2));  // no a x 2 variant ran
  EXPECT_FALSE(f.clone.has_value());
  EXPECT_EQ(StackClosedLoopOutcome(f).level, "partial");  // ahead in the mean, on one seed of two
  EXPECT_EQ(StackClosedLoopOutcome(ReadStackClosedLoop(TwoSeeds(run(0.5, 0.1), run(0.4, 0.3)))).level, "strong");
  EXPECT_EQ(StackClosedLoopOutcome(ReadStackClosedLoop(TwoSeeds(run(0.1, 0.5), run(0.2, 0.3)))).level, "weak");
}

TEST(Outcomes, ReadoutFiguresAreReadFromTheTypedStudies) {
  const auto kernel = [](double mix, double habit, double action, double idle, double freeze, double scratch) {
    StackKernelRun r;
    r.stack.mix_ratio = mix;
    r.stack.predictive_spread.habit_mixture = habit;
    r.stack.predictive_spread.true_action = action;
    r.stack.predictive_spread.idle = idle;
    for (const auto& [regime, mse] : {std::pair{"freeze", freeze}, std::pair{"finetune", 2.0}, std::pair{"scratch", scratch}}) {
      r.one_step_mse[regime]["16"] = mse;
      r.rollout_mse[regime]["16"] = mse;
    }
    return r;
  };
  const StackKernelChecks k = CheckStackKernel(TwoSeeds(kernel(3.0, 0.3, 0.02, 0.001, 1.0, 1.5), kernel(3.0, 0.3, 0.02, 0.001, 1.0, 1.5)), 16);
  EXPECT_TRUE(k.action_sensitive && k.branching_ordered && k.freeze_at_most_scratch_lowest_n &&
              k.freeze_at_most_finetune_lowest_n && k.freeze_rollout_at_most_scratch_lowest_n);
  const StackKernelChecks other =
      CheckStackKernel(TwoSeeds(kernel(1.5, 0.01, 0.02, 0.001, 3.0, 1.5), kernel(1.5, 0.01, 0.02, 0.001, 3.0, 1.5)), 16);
  EXPECT_FALSE(other.action_sensitive || other.branching_ordered || other.freeze_at_most_scratch_lowest_n ||
               other.freeze_at_most_finetune_lowest_n);

  inference::MultistepFigures m;
  m.ratios = {{"1", 1.5}, {"5", 3.0}, {"10", 6.0}};
  EXPECT_TRUE(ReadMultistep(TwoSeeds(m, m)).grows_with_horizon());
  EXPECT_EQ(MultistepOutcome(ReadMultistep(TwoSeeds(m, m))).level, "strong");
  m.ratios.erase("5");
  EXPECT_THROW(ReadMultistep(TwoSeeds(m, m)), std::invalid_argument);

  inference::FingerprintResult a, b;
  a.accuracy = 0.8, a.majority = 0.25, a.scramble = 0.2;
  b.accuracy = 0.6, b.majority = 0.25, b.scramble = 0.4;
  const FingerprintFigures fp = ReadFingerprint(TwoSeeds(a, b));
  EXPECT_DOUBLE_EQ(fp.accuracy, 0.7);
  EXPECT_FALSE(fp.scramble_below_majority());  // 0.3 against 0.25
  EXPECT_EQ(FingerprintOutcome(fp).level, "partial");
}

TEST(Outcomes, TheBestHabitDensityIsClearOnlyBeyondTheSeedsSpread) {
  const auto readout = [](double at_one, double at_two) {
    HabitReadout r;
    r.lambda["1"].win_rate = at_one;
    r.lambda["2"].win_rate = at_two;
    return r;
  };
  HabitDensityStudy study;
  study.densities = {models::HabitDensity::kGaussian, models::HabitDensity::kMixture};
  study.by_density = {TwoSeeds(readout(0.60, 0.70), readout(0.62, 0.72)), TwoSeeds(readout(0.70, 0.65), readout(0.72, 0.60))};
  HabitDensityFigures f = ReadHabitDensities(study, {1.0, 2.0});
  EXPECT_EQ(f.best_density, "mixture");
  EXPECT_TRUE(f.clear);  // 0.71 against 0.61, stds about 0.014 each
  EXPECT_EQ(f.best_lambda.at("gaussian"), 2.0);
  EXPECT_EQ(f.best_lambda.at("mixture"), 1.0);
  study.by_density[1] = TwoSeeds(readout(0.55, 0.6), readout(0.75, 0.6));  // mean 0.65, std 0.14
  f = ReadHabitDensities(study, {1.0, 2.0});
  EXPECT_EQ(f.best_density, "mixture");
  EXPECT_FALSE(f.clear);
}

TEST(Outcomes, EveryLadderRungHasARuleAFigureAndAStudy) {
  std::set<std::string> studies;
  for (const LadderReadout& rung : LadderReadouts()) {
    EXPECT_FALSE(rung.study.empty());
    EXPECT_NE(rung.figure, nullptr) << rung.readout;
    EXPECT_NE(rung.rule, nullptr) << rung.readout;
    const std::set<std::string> levels = {"", "strong", "partial", "weak", "opposite"};
    EXPECT_TRUE(levels.count(rung.paper_outcome)) << rung.paper_outcome;
    studies.insert(rung.study);
  }
  EXPECT_TRUE(studies.count("cross_task"));
  EXPECT_TRUE(studies.count("matched_state"));
}

// The best appearance weight is the lowest encoder share among the weights whose clean
// error stays within 1.25x of w = 0's; a collapsed encoder (no share) never counts.
TEST(Outcomes, TheBestAppearanceWeightKeepsTheJoints) {
  const auto run = [](double mse_at_10, std::optional<double> share_at_100) {
    PixelNuisanceRun r;
    auto& curve = r.appearance_curve.emplace();
    const auto point = [](double w, double mse, std::optional<double> share) {
      AppearanceCurvePoint p;
      p.appearance_weight = w;
      p.next_joint_mse_clean = mse;
      p.encoder_appearance_share = share;
      p.ratios.wrong_action = 2.0 + w / 100.0;
      p.ratios.second_camera = 1.5;
      return p;
    };
    curve["0"] = point(0.0, 0.01, 0.5);
    curve["10"] = point(10.0, mse_at_10, 0.2);
    curve["100"] = point(100.0, 0.011, share_at_100);
    return r;
  };
  const auto study = [&](double mse_at_10, std::optional<double> share_at_100) {
    return SeededRunsOf(std::vector<PixelNuisanceRun>{run(mse_at_10, share_at_100), run(mse_at_10, share_at_100)},
                        {0, 1}, SeedScope::kPipeline);
  };
  // w = 10 has the lowest share and keeps the joints.
  AppearanceCurveFigures f = ReadAppearanceCurve(study(0.012, 0.3));
  EXPECT_EQ(f.best_weight, 10.0);
  ASSERT_TRUE(f.share_at_best);
  EXPECT_DOUBLE_EQ(*f.share_at_best, 0.2);
  EXPECT_DOUBLE_EQ(f.mse_clean_at_best_over_at_zero, 1.2);
  EXPECT_DOUBLE_EQ(f.wrong_action_at_best_over_at_zero, 2.1 / 2.0);
  // Past 1.25x of w = 0's error it trades the joints away: w = 100 (share 0.3) is best.
  f = ReadAppearanceCurve(study(0.013, 0.3));
  EXPECT_EQ(f.best_weight, 100.0);
  // ... unless its encoder collapsed: then nothing beats w = 0.
  f = ReadAppearanceCurve(study(0.013, std::nullopt));
  EXPECT_EQ(f.best_weight, 0.0);
  EXPECT_THROW(ReadAppearanceCurve(SeededRunsOf(std::vector<PixelNuisanceRun>{PixelNuisanceRun{}}, {0},
                                                SeedScope::kPipeline)),
               std::invalid_argument);
}

// Freeze + g against scratch per budget, on the means over seeds.
TEST(Outcomes, FlowAdaptationCountsTheBudgetsFreezeWins) {
  const auto run = [](double freeze_mse_at_50) {
    FlowAdaptationRun r;
    const auto result = [](double mse, double log_density) {
      FlowAdaptationResult x;
      x.next_state_mse = mse;
      x.heldout_log_density = log_density;
      return x;
    };
    r.shots["5"] = {{"freeze", result(1.0, 2.0)}, {"scratch", result(3.0, 1.0)}};
    r.shots["50"] = {{"freeze", result(freeze_mse_at_50, 0.5)}, {"scratch", result(2.0, 1.0)}};
    return r;
  };
  // Seed means at N = 50: freeze (1.0 + 4.0) / 2 = 2.5 against scratch's 2.0.
  const SeededRuns<FlowAdaptationRun> study =
      SeededRunsOf(std::vector<FlowAdaptationRun>{run(1.0), run(4.0)}, {0, 1}, SeedScope::kTraining);
  const FlowAdaptationFigures f = ReadFlowAdaptation(study, {5, 50});
  EXPECT_EQ(f.budgets, 2);
  EXPECT_EQ(f.freeze_better_next_state_at, 1);
  EXPECT_EQ(f.freeze_better_log_density_at, 1);
  EXPECT_EQ(FlowPhysicsAdaptationOutcome(f).level, "weak");
  // The saved report's outcome reads back as the same level, and its runs as the same runs.
  EXPECT_EQ(FlowPhysicsAdaptationOutcome(nlohmann::json{{"outcome",
                                                         {{"freeze_better_next_state_at", 2},
                                                          {"freeze_better_log_density_at", 1},
                                                          {"budgets", 2}}}})
                .level,
            "partial");
  const auto back = internal::FieldsFromJson<FlowAdaptationRun>(study.report["per_seed"][1]);
  EXPECT_EQ(back.At(50, models::AdaptationRegime::kFreeze).next_state_mse, 4.0);
}

}  // namespace
}  // namespace hpn::studies
