#include <limits>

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

}  // namespace
}  // namespace hpn
