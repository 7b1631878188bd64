#include "hpn/inference/trial_metrics.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace hpn::inference {
namespace {

// Three trials of three operators with a pooled prior, each figure different.
std::vector<TrialRecord> ThreeTrials() {
  std::vector<TrialRecord> trials(3);
  const double physics[] = {0.1, 0.2, 0.4}, correct[] = {0.3, 0.5, 0.4}, pooled[] = {0.2, 0.1, 0.6};
  const double wins[] = {2.0, 1.0, 0.5};
  const int candidates[] = {4, 4, 2};
  for (int i = 0; i < 3; ++i) {
    TrialRecord& t = trials[i];
    t.operator_id = i;
    t.mass_physics_only = physics[i];
    t.mass_correct_habit = correct[i];
    t.mass_wrong_habit = physics[i] / 2;
    t.mass_pooled_habit = pooled[i];
    t.top1_correct_habit = i != 1;
    t.top1_pooled_habit = i == 2;
    t.top1_wrong_habit = 0.5;
    t.wins = wins[i];
    t.win_against = {0.5, 1.0, 0.0};
    t.num_candidates = candidates[i];
    t.gt_feasible = i == 0;
    t.effective_chance = 1.0 / (i + 1);
  }
  return trials;
}

TEST(TrialMetrics, MeansOverTrialsAreTheFiguresByHand) {
  const ReverseScoringResult r = AggregateTrials(ThreeTrials(), 3, 4, true);
  EXPECT_NEAR(r.mass_lift, ((0.3 - 0.1) + (0.5 - 0.2) + (0.4 - 0.4)) / 3, 1e-15);
  EXPECT_NEAR(r.habit_specific_lift, ((0.3 - 0.2) + (0.5 - 0.1) + (0.4 - 0.6)) / 3, 1e-15);
  EXPECT_NEAR(r.win_rate, (2.0 + 1.0 + 0.5) / (3 * 2), 1e-15);  // wins over trials x wrong operators
  EXPECT_NEAR(r.top1_correct_habit, 2.0 / 3, 1e-15);
  EXPECT_NEAR(r.top1_pooled_habit, 1.0 / 3, 1e-15);
  EXPECT_NEAR(r.top1_chance, (0.25 + 0.25 + 0.5) / 3, 1e-15);
  EXPECT_NEAR(r.mean_candidates, 10.0 / 3, 1e-15);
  EXPECT_NEAR(r.gt_feasible, 1.0 / 3, 1e-15);
  EXPECT_NEAR(r.effective_chance, (1.0 + 0.5 + 1.0 / 3) / 3, 1e-15);
}

TEST(TrialMetrics, ReportHoldsEveryRowAtItsKeyAndUndefinedOnesAsNull) {
  std::vector<TrialRecord> one_operator = ThreeTrials();
  for (TrialRecord& t : one_operator) {
    t.operator_id = 0;
    t.win_against = {0.5};
  }
  const nlohmann::json j = AggregateTrials(one_operator, 1, 4, false).ToJson();
  const std::set<std::string> undefined = {"mass_gt.wrong_habit", "mass_gt.pooled_habit", "habit_specific_lift",
                                           "win_rate", "top1.wrong_habit", "top1.pooled_habit"};
  const ReverseScoringResult r = AggregateTrials(one_operator, 1, 4, false);
  for (const TrialMetric& m : TrialMetrics()) {
    std::string pointer = std::string("/") + m.key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    const nlohmann::json& value = j.at(nlohmann::json::json_pointer(pointer));
    if (undefined.contains(m.key)) {
      EXPECT_TRUE(value.is_null()) << m.key;
      EXPECT_TRUE(std::isnan(r.*m.mean)) << m.key;
    } else {
      EXPECT_EQ(value.get<double>(), r.*m.mean) << m.key;
    }
  }
}

// Each row's key is a key the score report's schema requires, so a row added to the table
// without its place in the schema (or renamed in one of them) fails here.
TEST(TrialMetrics, EveryKeyIsRequiredByTheScoreSchema) {
  const nlohmann::json schema =
      nlohmann::json::parse(testing::ReadBytes(std::string(HPN_SOURCE_DIR) + "/docs/schemas/score.schema.json"));
  const nlohmann::json& figures = schema["$defs"]["scoring_figures"];
  const auto required = [](const nlohmann::json& object, const std::string& key) {
    for (const auto& r : object["required"]) {
      if (r == key) return true;
    }
    return false;
  };
  for (const TrialMetric& m : TrialMetrics()) {
    const std::string key = m.key;
    const size_t dot = key.find('.');
    ASSERT_TRUE(required(figures, key.substr(0, dot))) << key;
    if (dot == std::string::npos) continue;
    const std::string inner = key.substr(dot + 1);
    const bool in_prior = required(schema["$defs"]["by_prior"], inner);
    const bool in_own = figures["properties"][key.substr(0, dot)].contains("required") &&
                        required(figures["properties"][key.substr(0, dot)], inner);
    EXPECT_TRUE(in_prior || in_own) << key;
  }
}

TEST(TrialMetrics, AnUnknownKeyIsRefusedNamingTheKeys) {
  EXPECT_STREQ(FindTrialMetric("win_rate").key, "win_rate");
  try {
    FindTrialMetric("win_rat");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("win_rat'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mass_lift"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hpn::inference
