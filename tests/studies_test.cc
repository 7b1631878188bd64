// The studies layer's reverse scoring: what a seed repeats, and the intervals' resampling
// units (docs/method.md §2.6, §8).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/studies/matched_state_study.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "hpn/studies/scoring_intervals.h"

namespace hpn::studies {
namespace {

// A run of `episodes` episodes with `per_episode` trials each; the lift of episode e's
// trials is `lift_of(e)`, every win rate 1.
inference::ReverseScoringResult SyntheticRun(int episodes, int per_episode, double (*lift_of)(int)) {
  inference::ReverseScoringResult run;
  run.num_operators = 2;
  run.mass_gt_pooled_habit = 0.5;
  for (int e = 0; e < episodes; ++e) {
    for (int t = 0; t < per_episode; ++t) {
      inference::TrialRecord r;
      r.episode_id = e;
      r.mass_physics_only = 0.1;
      r.mass_correct_habit = 0.1 + lift_of(e);
      r.mass_pooled_habit = 0.1;
      r.wins = 1.0;
      run.trials.push_back(r);
    }
  }
  return run;
}

// The subtle preset's promise (arm7_world.h): on the default corpus (K = 8, 64 test
// episodes), operator identification over pipeline seeds lands in 0.15-0.35, near the
// paper's DROID regime; the distinct preset's is far above it. (A smaller world moves in
// steps of 1/64 or coarser and has fewer steps per episode to sum evidence over.)
TEST(WorldPresets, SubtleHabitsIdentifyOperatorsInTheirBand) {
  const auto top1 = [](const nlohmann::json& world, uint64_t seed) {
    StudyWorldOptions options;
    options.world_options = world;
    const StudyWorld w = MakeStudyWorld(options, seed, {.f = false, .habits = true});
    EXPECT_GE(w.split.test.episodes.size(), 64u);
    return inference::IdentifyOperators(*w.habits, w.split.test).top1;
  };
  double mean = 0.0;
  for (uint64_t seed : {0, 1, 2}) mean += top1({{"habit_preset", "subtle"}}, seed) / 3.0;
  EXPECT_GE(mean, 0.15);
  EXPECT_LE(mean, 0.35);
  EXPECT_GT(top1(nlohmann::json::object(), 0), 0.6);
}

// Identical operators (habit spread 0) leave nothing to find at matched states: S / H at
// its permutation null and the classifier at a random neighbour's label, although S / H
// itself sits above 1; distinct operators are far above both.
TEST(MatchedStates, IdenticalOperatorsReadAsTheNull) {
  MatchedStateOptions options;
  options.radii.clear();
  models::Arm7Options same;
  same.habits.spread = 0.0;
  for (uint64_t seed : {0, 1}) {
    const MatchedStateRun r = MatchedStates(models::GenerateArm7(same, seed), options);
    ASSERT_TRUE(r.excess_s_over_h) << seed;
    EXPECT_NEAR(*r.excess_s_over_h, 1.0, 0.06) << seed;
    EXPECT_NEAR(r.excess_accuracy, 0.0, 0.05) << seed;
  }
  const MatchedStateRun distinct = MatchedStates(models::GenerateArm7(models::Arm7Options{}, 0), options);
  ASSERT_TRUE(distinct.excess_s_over_h);
  EXPECT_GT(*distinct.excess_s_over_h, 1.5);
  EXPECT_GT(distinct.excess_accuracy, 0.2);
}

TEST(ScoringIntervals, CandidateSeedsShareTheirEpisodes) {
  // Three candidate seeds over the same 10 episodes are 10 clusters, not 30: repeating
  // the candidates adds no independent episodes.
  const auto run = SyntheticRun(10, 5, [](int e) { return 0.01 * e; });
  const std::vector<inference::ReverseScoringResult> runs = {run, run, run};
  const ScoringIntervalSet shared = ScoringIntervals(runs, {}, true, {});
  EXPECT_EQ(shared.num_episodes_resampled, 10);
  const ScoringIntervalSet one = ScoringIntervals({run}, {}, true, {});
  EXPECT_EQ(shared.mass_lift.low, one.mass_lift.low);  // same clusters, same resampling seed
  EXPECT_EQ(shared.mass_lift.high, one.mass_lift.high);
  const ScoringIntervalSet independent = ScoringIntervals(runs, {}, false, {});
  EXPECT_EQ(independent.num_episodes_resampled, 30);
  EXPECT_NE(std::string(independent.ToJson()["method"]).find("runs, then test episodes"), std::string::npos);
}

TEST(ScoringIntervals, IndependentRunsCarryTheSpreadBetweenThem) {
  // Two pipelines whose lifts differ by far more than their episodes do: drawing the runs
  // first widens the interval to cover both; pooling their episodes would not.
  const auto low = SyntheticRun(20, 3, [](int e) { return 0.10 + 0.001 * (e % 3); });
  const auto high = SyntheticRun(20, 3, [](int e) { return 0.30 + 0.001 * (e % 3); });
  const ScoringIntervalSet two_level = ScoringIntervals({low, high}, {}, false, {});
  EXPECT_LT(two_level.mass_lift.low, 0.105);
  EXPECT_GT(two_level.mass_lift.high, 0.295);
  const ScoringIntervalSet pooled = ScoringIntervals({low, high}, {}, true, {});
  EXPECT_GT(pooled.mass_lift.low, 0.15);
  EXPECT_LT(pooled.mass_lift.high, 0.25);
  // The report's keys, and null where a figure has none (no identification here).
  const nlohmann::json j = pooled.ToJson();
  EXPECT_EQ(j["mass_lift"][0].get<double>(), pooled.mass_lift.low);
  ASSERT_TRUE(pooled.habit_specific_lift.has_value());
  EXPECT_EQ(j["habit_specific_lift"][1].get<double>(), pooled.habit_specific_lift->high);
  ASSERT_TRUE(pooled.win_rate.has_value());  // every trial beats the one wrong operator
  EXPECT_EQ(j["win_rate_above_half"], true);
  EXPECT_FALSE(pooled.operator_id_top1.has_value());
  EXPECT_TRUE(j["operator_id_top1"].is_null());
}

TEST(RunReverseScoringStudy, PipelineSeedsRedrawTheWorld) {
  ReverseScoringStudyOptions options;
  options.world = StudyWorldOptions::Quick();
  options.world.f_training.train.epochs = 5;
  options.world.habit_training.train.epochs = 5;
  options.scope = SeedScope::kPipeline;
  options.seeds = {3, 4};
  options.scoring.num_trials = 40;
  options.scoring.candidates.num_candidates = 8;
  const ReverseScoringStudy study = RunReverseScoringStudy(options);
  const nlohmann::json& r = study.scoring.report;
  EXPECT_EQ(r["std_over"], "pipeline");
  // The typed runs' figures are the report's (the report aggregates its JSON leaves, the
  // runs their fields): the same means, stds and per-seed figures.
  const ScoringRuns& typed = study.scoring;
  ASSERT_EQ(typed.runs.size(), 2u);
  EXPECT_EQ(typed.seeds, options.seeds);
  EXPECT_EQ(typed.scope, SeedScope::kPipeline);
  EXPECT_DOUBLE_EQ(typed.Mean(&ScoringRun::mass_lift), r["mass_lift"].get<double>());
  EXPECT_DOUBLE_EQ(typed.Std(&ScoringRun::win_rate), r["std"]["win_rate"].get<double>());
  EXPECT_EQ(typed.PerSeed(&ScoringRun::operator_id_top1)[1], r["per_seed"][1]["operator_id_top1"].get<double>());
  ASSERT_EQ(study.shuffle.size(), 2u);
  EXPECT_EQ(study.shuffle[1].ratio, r["per_seed"][1]["ratios"]["shuffle"].get<double>());
  ASSERT_EQ(r["per_seed"].size(), 2u);
  EXPECT_EQ(r["per_seed"][0]["seed"], 3);
  // Another world per seed: f's errors differ, not only the candidates.
  EXPECT_NE(r["per_seed"][0]["mse"]["true"], r["per_seed"][1]["mse"]["true"]);
  EXPECT_NE(std::string(r["intervals"]["method"]).find("runs, then"), std::string::npos);
  options.scope = SeedScope::kTraining;
  EXPECT_THROW(RunReverseScoringStudy(options), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::studies
