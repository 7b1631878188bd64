#include "hpn/inference/trial_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace hpn::inference {
namespace {

// Four trials of three operators with a pooled prior, the figures of each row different.
std::vector<TrialRecord> FourTrials() {
  std::vector<TrialRecord> trials(4);
  const double physics[] = {0.1, 0.2, 0.4, 0.3}, correct[] = {0.3, 0.5, 0.4, 0.6}, pooled[] = {0.2, 0.1, 0.6, 0.5};
  const double wins[] = {2.0, 1.0, 0.5, 0.0}, top1_wrong[] = {0.5, 0.0, 1.0, 0.5};
  const int candidates[] = {4, 4, 2, 8};
  for (int i = 0; i < 4; ++i) {
    TrialRecord& t = trials[i];
    t.operator_id = i % 3;
    t.mass_physics_only = physics[i];
    t.mass_correct_habit = correct[i];
    t.mass_wrong_habit = physics[i] / 2;
    t.mass_pooled_habit = pooled[i];
    t.top1_physics_only = i == 1;             // 1 of 4
    t.top1_correct_habit = i != 2;            // 3 of 4
    t.top1_pooled_habit = i >= 2;             // 2 of 4
    t.top1_wrong_habit = top1_wrong[i];
    t.wins = wins[i];
    t.win_against = {0.5, 1.0, 0.0};
    t.num_candidates = candidates[i];
    t.gt_feasible = true;                     // 4 of 4
    t.effective_chance = 1.0 / (i + 1);
  }
  return trials;
}

// Each row's mean over FourTrials(), by hand.
std::map<std::string, double> FiguresByHand() {
  return {{"mass_gt.physics_only", (0.1 + 0.2 + 0.4 + 0.3) / 4},
          {"mass_gt.correct_habit", (0.3 + 0.5 + 0.4 + 0.6) / 4},
          {"mass_gt.wrong_habit", (0.05 + 0.1 + 0.2 + 0.15) / 4},
          {"mass_gt.pooled_habit", (0.2 + 0.1 + 0.6 + 0.5) / 4},
          {"mass_lift", (0.2 + 0.3 + 0.0 + 0.3) / 4},
          {"habit_specific_lift", (0.1 + 0.4 - 0.2 + 0.1) / 4},
          {"win_rate", (2.0 + 1.0 + 0.5 + 0.0) / (4 * 2)},  // wins over trials x wrong operators
          {"top1.physics_only", 0.25},
          {"top1.correct_habit", 0.75},
          {"top1.wrong_habit", 0.5},
          {"top1.pooled_habit", 0.5},
          {"top1.chance", (0.25 + 0.25 + 0.5 + 0.125) / 4},
          {"gt_feasible", 1.0},
          {"effective_chance", (1.0 + 0.5 + 1.0 / 3 + 0.25) / 4},
          {"mean_candidates", 18.0 / 4}};
}

std::string Pointer(const char* key) {
  std::string pointer = std::string("/") + key;
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  return pointer;
}

TEST(TrialMetrics, EveryRowIsItsFigureByHandInTheResultAndTheReport) {
  const ReverseScoringResult r = AggregateTrials(FourTrials(), 3, 8, true);
  const nlohmann::json j = r.ToJson();
  const std::map<std::string, double> expected = FiguresByHand();
  std::set<std::string> rows;
  for (const TrialMetric& m : TrialMetrics()) {
    rows.insert(m.key);
    ASSERT_TRUE(expected.contains(m.key)) << m.key << " has no figure by hand here";
    EXPECT_NEAR(r.*m.mean, expected.at(m.key), 1e-15) << m.key;
    EXPECT_NEAR(j.at(nlohmann::json::json_pointer(Pointer(m.key))).get<double>(), expected.at(m.key), 1e-15) << m.key;
  }
  EXPECT_EQ(rows.size(), expected.size());  // every figure by hand has its row, once
  // The figures beside the table.
  EXPECT_EQ(j["num_trials"], 4);
  EXPECT_EQ(j["num_operators"], 3);
  EXPECT_EQ(j["win_matrix"][0][1], 1.0);
}

TEST(TrialMetrics, EveryRowHasItsOwnField) {
  ReverseScoringResult r;
  int i = 0;
  for (const TrialMetric& m : TrialMetrics()) r.*m.mean = ++i;
  i = 0;
  for (const TrialMetric& m : TrialMetrics()) EXPECT_EQ(r.*m.mean, ++i) << m.key << " shares its field with another row";
}

TEST(TrialMetrics, ANaNInAnAlwaysDefinedFigureStaysANumberForTheWriterToRefuse) {
  std::vector<TrialRecord> trials = FourTrials();
  trials[0].mass_physics_only = std::nan("");
  const nlohmann::json j = AggregateTrials(trials, 3, 8, true).ToJson();
  ASSERT_TRUE(j["mass_gt"]["physics_only"].is_number_float());
  EXPECT_TRUE(std::isnan(j["mass_gt"]["physics_only"].get<double>()));
}

TEST(TrialMetrics, ReportHoldsEveryRowAtItsKeyAndUndefinedOnesAsNull) {
  std::vector<TrialRecord> one_operator = FourTrials();
  for (TrialRecord& t : one_operator) {
    t.operator_id = 0;
    t.win_against = {0.5};
  }
  const nlohmann::json j = AggregateTrials(one_operator, 1, 4, false).ToJson();
  const std::set<std::string> undefined = {"mass_gt.wrong_habit", "mass_gt.pooled_habit", "habit_specific_lift",
                                           "win_rate", "top1.wrong_habit", "top1.pooled_habit"};
  const ReverseScoringResult r = AggregateTrials(one_operator, 1, 4, false);
  const std::map<std::string, double> by_hand = FiguresByHand();
  for (const TrialMetric& m : TrialMetrics()) {
    const nlohmann::json& value = j.at(nlohmann::json::json_pointer(Pointer(m.key)));
    if (undefined.contains(m.key)) {
      EXPECT_TRUE(value.is_null()) << m.key;
      EXPECT_TRUE(std::isnan(r.*m.mean)) << m.key;
    } else {
      EXPECT_NEAR(value.get<double>(), by_hand.at(m.key), 1e-15) << m.key;  // one operator's trials: the same means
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
