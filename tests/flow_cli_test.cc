// hpn flow toy | train | sample | logp | physics, run as a user would.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::CountLines;
using testing::Result;
using testing::RunHpn;

TEST(FlowCli, ToyWritesTheReportKeysOverSeeds) {
  testing::TempDir dir;
  const std::string out = (dir / "toy.json").string(), csv = (dir / "toy.csv").string();
  const Result r = RunHpn("flow toy --source 8gaussians --target moons --method otcfm --iterations 150 --samples 200 "
                          "--seeds 0,1 --samples-csv " + csv + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json report = testing::ReadJsonFile(out);
  for (const char* key : {"w2", "nfe", "iterations_per_second"}) {
    EXPECT_TRUE(report[key].is_number()) << key;
    EXPECT_TRUE(report["std"][key].is_number()) << key;
  }
  EXPECT_EQ(report["per_seed"].size(), 2u);
  EXPECT_EQ(report["config"]["training"]["method"], "otcfm");
  EXPECT_EQ(report["config"]["source"], "8gaussians");
  // source, three trajectory snapshots, generated and target: 6 x 200 rows and a header
  EXPECT_EQ(CountLines(testing::ReadBytes(csv)), 6u * 200 + 1);
}

TEST(FlowCli, TrainSampleLogpRoundTrip) {
  testing::TempDir dir;
  const std::string model = (dir / "flow.json").string(), samples = (dir / "s.csv").string(),
                    logp = (dir / "logp.csv").string();
  ASSERT_EQ(RunHpn("flow train --target moons --source standard_normal --iterations 200 --checkpoint-every 100 -q "
                   "--out " + model).exit_code, 0);
  EXPECT_EQ(testing::ReadJsonFile(model)["hpn_model"], "flow");
  const Result s = RunHpn("flow sample --model " + model + " --count 50 --seed 3 --out " + samples);
  ASSERT_EQ(s.exit_code, 0) << s.out;
  EXPECT_NE(s.out.find("NFE"), std::string::npos);
  EXPECT_EQ(CountLines(testing::ReadBytes(samples)), 51u);
  const Result again = RunHpn("flow sample --model " + model + " --count 50 --seed 3 -q --out " + (dir / "t.csv").string());
  EXPECT_EQ(testing::ReadBytes(samples), testing::ReadBytes(dir / "t.csv"));  // same seed, same bytes
  ASSERT_EQ(RunHpn("flow logp --model " + model + " --points " + samples + " -q --out " + logp).exit_code, 0);
  EXPECT_EQ(CountLines(testing::ReadBytes(logp)), 51u);
}

TEST(FlowCli, PhysicsFlowOnADatasetAndScoreWithIt) {
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), model = (dir / "pflow.json").string(),
                    report = (dir / "physics.json").string();
  ASSERT_EQ(RunHpn("generate --world arm7 --seed 2 --operators 3 --tasks 2 --episodes 2 --steps 30 --out " + data)
                .exit_code, 0);
  const Result p = RunHpn("flow physics --data " + data + " --iterations 300 --hidden 32,32 --seeds 0 -q --out " + report);
  ASSERT_EQ(p.exit_code, 0) << p.out;
  const nlohmann::json physics = testing::ReadJsonFile(report);
  EXPECT_GT(physics["ratios"]["cfm_shuffle"].get<double>(), 1.0);
  EXPECT_TRUE(physics["cfm_loss"]["true"].is_number());
  ASSERT_EQ(RunHpn("flow train --data " + data + " --iterations 300 --hidden 32,32 -q --out " + model).exit_code, 0);
  const Result logp = RunHpn("flow logp --model " + model + " --data " + data + " -q --out " + (dir / "l.csv").string());
  EXPECT_EQ(logp.exit_code, 0) << logp.out;
  const std::string f = (dir / "f.json").string(), g = (dir / "g.json").string(), scored = (dir / "s.json").string();
  ASSERT_EQ(RunHpn("train dynamics --data " + data + " --model residual --hidden 16 --epochs 2 --seed 0 -q --out " + f)
                .exit_code, 0);
  ASSERT_EQ(RunHpn("train habit --data " + data + " --hidden 8 --epochs 2 --seed 0 -q --out " + g).exit_code, 0);
  const std::string score = "score --data " + data + " --dynamics " + f + " --habits " + g +
                            " --trials 10 --candidates 4 --generators dataset,shuffled -q --out " + scored;
  const Result s = RunHpn(score + " --physics flow --flow " + model);
  ASSERT_EQ(s.exit_code, 0) << s.out;
  const nlohmann::json scoring = testing::ReadJsonFile(scored);
  EXPECT_EQ(scoring["config"]["physics"], "flow");
  EXPECT_TRUE(scoring["mass_gt"]["physics_only"].is_number());
  EXPECT_EQ(RunHpn(score + " --physics flow").exit_code, 2);  // no --flow
}

TEST(FlowCli, AdaptReportsBothRegimesPerBudget) {
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), report = (dir / "adapt.json").string();
  ASSERT_EQ(RunHpn("generate --world arm7 --seed 2 --operators 3 --tasks 2 --episodes 2 --steps 30 --out " + data)
                .exit_code, 0);
  const Result r = RunHpn("flow adapt --data " + data + " --operator 1 --shots 5,10 --iterations 200 --hidden 32,32 "
                          "--interface-iterations 50 --scratch-iterations 50 --heldout 20 --seeds 0,1 -q --out " + report);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = testing::ReadJsonFile(report);
  for (const char* n : {"5", "10"}) {
    for (const char* regime : {"freeze", "scratch"}) {
      EXPECT_TRUE(j["shots"][n][regime]["heldout_log_density"].is_number()) << n << regime;
      EXPECT_TRUE(j["std"]["shots"][n][regime]["next_state_mse"].is_number()) << n << regime;
    }
  }
  EXPECT_TRUE(j["true_actions"]["next_state_mse"].is_number());
  EXPECT_NE(RunHpn("flow adapt --data " + data + " --operator 7 --out " + report).exit_code, 0);
}

TEST(FlowCli, BadInputIsOneLineAndNonZero) {
  testing::TempDir dir;
  const std::string model = (dir / "flow.json").string(), points = (dir / "p.csv").string();
  ASSERT_EQ(RunHpn("flow train --target moons --iterations 20 -q --out " + model).exit_code, 0);
  testing::WriteBytes(points, "x,y\n0.5,nan\n");
  for (const std::string& arguments : std::vector<std::string>{
           "flow toy --source moons --out " + (dir / "r.json").string(),
           "flow toy --method rfm --out " + (dir / "r.json").string(),
           "flow logp --model " + model + " --points " + points + " --out " + (dir / "l.csv").string(),
           "flow logp --model " + points + " --points " + points + " --out " + (dir / "l.csv").string(),
           "flow train --target moons --data x.h5 --out " + (dir / "m.json").string(), "flow frobnicate"}) {
    const Result r = RunHpn(arguments);
    EXPECT_NE(r.exit_code, 0) << arguments;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "l.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
}

}  // namespace
}  // namespace hpn
