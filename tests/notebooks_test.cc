// Every notebook's --quick mode on its quick world: it runs, its report keys are there,
// and its qualitative outcome holds (PROTOCOL §3, §5).
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

// Runs notebooks_cpp/<name> --quick --out DIR and returns DIR/report.json.
nlohmann::json RunQuick(const std::string& name, const testing::TempDir& dir) {
  const std::string command = std::string(HPN_NOTEBOOK_DIR) + "/" + name + " --quick --seed 0 --out " +
                              (dir / name).string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << output;
  EXPECT_TRUE(std::filesystem::exists(dir / name / "report.md"));
  std::ifstream in(dir / name / "report.json");
  return nlohmann::json::parse(in);
}

TEST(Notebooks, InterventionsRaiseTheError) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("interventions", dir);
  for (const char* key : {"shuffle", "mix", "swap_user", "zero"}) {
    EXPECT_GT(r["ratios"][key].get<double>(), 1.0) << key;
    EXPECT_TRUE(r["std"]["ratios"][key].is_number()) << key;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "interventions" / "ratios.svg"));
  EXPECT_EQ(r["notebook"], "interventions");
  EXPECT_TRUE(r["config"]["f"].is_object());
}

TEST(Notebooks, MultistepRatiosGrowWithTheHorizon) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("multistep", dir);
  const double h1 = r["ratios"]["1"].get<double>(), h5 = r["ratios"]["5"].get<double>(),
               h10 = r["ratios"]["10"].get<double>();
  EXPECT_GT(h1, 1.0);
  EXPECT_LT(h1, h5);
  EXPECT_LT(h5, h10);
  EXPECT_TRUE(r["outcome"]["grows_with_horizon"].get<bool>());
}

TEST(Notebooks, FlowToysOtcfmBeatsIcfmWithFewerEvaluations) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("flow_toys", dir);
  EXPECT_LE(r["w2"]["otcfm"].get<double>(), r["w2"]["icfm"].get<double>());
  EXPECT_LT(r["nfe"]["otcfm"].get<double>(), r["nfe"]["icfm"].get<double>());
  EXPECT_TRUE(r["std"]["w2"]["otcfm"].is_number());
  EXPECT_TRUE(std::filesystem::exists(dir / "flow_toys" / "trajectories.svg"));
}

TEST(Notebooks, BadArgumentsAreOneLine) {
  const testing::Result r = testing::RunHpn("--version");  // the tool is there; now a notebook:
  ASSERT_EQ(r.exit_code, 0);
  const std::string command = std::string(HPN_NOTEBOOK_DIR) + "/interventions --frobnicate 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[1024];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  EXPECT_NE(pclose(pipe), 0);
  EXPECT_EQ(testing::CountLines(output), 1u) << output;
}

}  // namespace
}  // namespace hpn
