#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "hpn/report.h"
#include "test_util.h"

namespace hpn {
namespace {

TEST(Report, SummaryHasStableKeysAndCounts) {
  const Dataset d = testing::SmallArm7Dataset();
  const nlohmann::json s = SummarizeDataset(d);
  EXPECT_EQ(s["num_operators"], 3);
  EXPECT_EQ(s["num_tasks"], 2);
  EXPECT_EQ(s["num_episodes"], 12);
  EXPECT_EQ(s["num_transitions"], 12 * 24);
  ASSERT_EQ(s["operators"].size(), 3u);
  EXPECT_EQ(s["operators"][1]["num_transitions"], 4 * 24);
  EXPECT_EQ(s["operators"][1]["action_mean"].size(), 7u);
  EXPECT_GT(s["operators"][1]["action_std"][0].get<double>(), 0.0);
  EXPECT_EQ(s["tasks"][0]["num_episodes"], 6);
  EXPECT_NE(FormatDatasetSummary(s).find("op2"), std::string::npos);
}

TEST(Report, WritesSameBytesForSameReport) {
  testing::TempDir dir;
  const nlohmann::json r = {{"seed", 3}, {"mass_lift", 0.04}, {"config", {{"k", 8}}}};
  WriteJsonReport(r, dir / "a.json");
  WriteJsonReport(r, dir / "b.json");
  EXPECT_EQ(testing::ReadBytes(dir / "a.json"), testing::ReadBytes(dir / "b.json"));
  EXPECT_EQ(nlohmann::json::parse(testing::ReadBytes(dir / "a.json")), r);
}

TEST(Report, RefusesNonFiniteValueAndNamesIt) {
  testing::TempDir dir;
  const nlohmann::json r = {{"ratios", {{"shuffle", std::numeric_limits<double>::infinity()}}}};
  try {
    WriteJsonReport(r, dir / "r.json");
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("ratios.shuffle"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
}

TEST(AggregateRuns, SampleStdTwoPassWithoutCancellation) {
  // Around 1e8 the one-pass sum-of-squares formula loses every digit of a spread of 1.
  const nlohmann::json a = AggregateRuns({{{"x", 1e8 + 1}}, {{"x", 1e8 + 2}}, {{"x", 1e8 + 3}}});
  EXPECT_DOUBLE_EQ(a["mean"]["x"].get<double>(), 1e8 + 2);
  EXPECT_DOUBLE_EQ(a["std"]["x"].get<double>(), 1.0);  // n - 1 in the denominator
}

TEST(AggregateRuns, OneRunHasUndefinedStd) {
  const nlohmann::json a = AggregateRuns({{{"x", 0.5}, {"n", 3}}});
  EXPECT_DOUBLE_EQ(a["mean"]["x"].get<double>(), 0.5);
  EXPECT_TRUE(a["std"]["x"].is_null());
}

TEST(AggregateRuns, SharedCountsAndLabelsStayAsTheyAreWithoutStd) {
  const nlohmann::json a = AggregateRuns({{{"num_trials", 10}, {"horizons", {1, 2}}, {"name", "op0"}, {"x", 1.0}},
                                          {{"num_trials", 10}, {"horizons", {1, 2}}, {"name", "op0"}, {"x", 2.0}}});
  EXPECT_TRUE(a["mean"]["num_trials"].is_number_integer());
  EXPECT_EQ(a["mean"]["num_trials"], 10);
  EXPECT_EQ(a["mean"]["horizons"], nlohmann::json({1, 2}));
  EXPECT_EQ(a["mean"]["name"], "op0");
  EXPECT_EQ(a["std"], nlohmann::json({{"x", std::sqrt(0.5)}}));
}

TEST(AggregateRuns, LabelsThatDifferAreNull) {
  const nlohmann::json a = AggregateRuns({{{"success", true}, {"message", "ok"}}, {{"success", false}, {"message", "ok"}}});
  EXPECT_TRUE(a["mean"]["success"].is_null());
  EXPECT_EQ(a["mean"]["message"], "ok");
}

TEST(AggregateRuns, CountsThatDifferGetAMeanAndAStd) {
  const nlohmann::json a = AggregateRuns({{{"solver_failures", 1}}, {{"solver_failures", 3}}});
  EXPECT_DOUBLE_EQ(a["mean"]["solver_failures"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(a["std"]["solver_failures"].get<double>(), std::sqrt(2.0));
}

TEST(AggregateRuns, AnUndefinedFigureInAnyRunIsNull) {
  const nlohmann::json a = AggregateRuns({{{"win_rate", nullptr}}, {{"win_rate", 0.6}}});
  EXPECT_TRUE(a["mean"]["win_rate"].is_null());
  EXPECT_TRUE(a["std"]["win_rate"].is_null());
  EXPECT_THROW(AggregateRuns({}), std::invalid_argument);
}

}  // namespace
}  // namespace hpn
