// The outcome rules of hpn/studies/outcomes.h: each level at its thresholds, and every
// ladder rung reading a report shaped as its study writes it.
#include <set>
#include <string>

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
  const nlohmann::json paper = {{"win_rate_held_out", 0.57}, {"win_rate_in_task", 0.6}, {"habit_mse_ratio", 1.0}};
  EXPECT_EQ(CrossTaskHabitOutcome(paper).level, "weak");
  nlohmann::json transfers = paper;
  transfers["win_rate_held_out"] = 0.7;
  EXPECT_EQ(CrossTaskHabitOutcome(transfers).level, "strong");
  transfers["habit_mse_ratio"] = 2.0;
  EXPECT_EQ(CrossTaskHabitOutcome(transfers).level, "partial");
  transfers["win_rate_held_out"] = 0.3;
  EXPECT_EQ(CrossTaskHabitOutcome(transfers).level, "opposite");

  const auto physics = [](double ratio, double held_out) {
    return nlohmann::json{{"physics_mse_ratio", ratio}, {"gt_feasible_held_out", held_out}, {"gt_feasible_in_task", 0.95}};
  };
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(1.3, 0.93)).level, "strong");
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(2.0, 0.93)).level, "partial");
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(2.0, 0.8)).level, "weak");
  EXPECT_EQ(CrossTaskPhysicsOutcome(physics(9.1, 0.46)).level, "opposite");  // the SCM's shared f, clearly not learned

  const auto matched = [](double excess_ratio, double excess_accuracy) {
    return nlohmann::json{{"s_over_h", 1.1 * excess_ratio}, {"excess_s_over_h", excess_ratio}, {"accuracy", 0.5 + excess_accuracy},
                          {"excess_accuracy", excess_accuracy}};
  };
  EXPECT_EQ(MatchedStateOutcome(matched(2.25, 0.43)).level, "strong");  // the paper's S >~ H
  EXPECT_EQ(MatchedStateOutcome(matched(0.95, 0.2)).level, "partial");
  EXPECT_EQ(MatchedStateOutcome(matched(1.0, 0.0)).level, "weak");
  EXPECT_EQ(MatchedStateOutcome(matched(0.7, -0.2)).level, "opposite");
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
  // A saved report without a figure the rule reads is refused, not read as false.
  EXPECT_THROW(LowShotOutcome(nlohmann::json{{"outcome", {{"freeze_gain_at_lowest_n", 2.0}}}}), nlohmann::json::exception);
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

}  // namespace
}  // namespace hpn::studies
