// hpn intervene | multistep | louo | fingerprint | pixel, run as a user would.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::CountLines;
using testing::Result;
using testing::RunHpn;

TEST(ReadoutsCli, EveryReadoutWritesItsStableKeys) {
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), f = (dir / "f.json").string(), g = (dir / "g.json").string();
  ASSERT_EQ(RunHpn("generate --world arm7 --seed 2 --operators 3 --tasks 2 --episodes 3 --steps 30 --out " + data)
                .exit_code, 0);
  ASSERT_EQ(RunHpn("train dynamics --data " + data + " --model residual --hidden 32 --epochs 10 --seed 0 -q --out " + f)
                .exit_code, 0);
  ASSERT_EQ(RunHpn("train habit --data " + data + " --pooled --hidden 16 --epochs 10 --seed 0 -q --out " + g).exit_code,
            0);

  const std::string intervene = (dir / "i.json").string(), items = (dir / "items.csv").string();
  const Result i = RunHpn("intervene --data " + data + " --dynamics " + f + " --items-csv " + items + " --out " + intervene);
  ASSERT_EQ(i.exit_code, 0) << i.out;
  const nlohmann::json ij = testing::ReadJsonFile(intervene);
  for (const char* key : {"shuffle", "mix", "swap_user", "zero"}) {
    EXPECT_TRUE(ij["ratios"][key].is_number()) << key;
    EXPECT_TRUE(ij["std"]["ratios"][key].is_number()) << key;
  }
  EXPECT_EQ(ij["seeds"].size(), 3u);
  EXPECT_GT(CountLines(testing::ReadBytes(items)), 4u);

  const std::string multistep = (dir / "m.json").string();
  ASSERT_EQ(RunHpn("multistep --data " + data + " --dynamics " + f + " --seeds 0 -q --out " + multistep).exit_code, 0);
  for (const char* h : {"1", "5", "10"}) EXPECT_TRUE(testing::ReadJsonFile(multistep)["ratios"][h].is_number()) << h;

  const std::string fingerprint = (dir / "fp.json").string();
  ASSERT_EQ(RunHpn("fingerprint --data " + data + " --habits " + g + " -q --out " + fingerprint).exit_code, 0);
  for (const char* key : {"accuracy", "majority", "scramble"}) {
    EXPECT_TRUE(testing::ReadJsonFile(fingerprint)[key].is_number()) << key;
  }

  const std::string louo = (dir / "l.json").string();
  ASSERT_EQ(RunHpn("louo --data " + data + " --hidden 16 --epochs 3 --operators 0,1 -q --out " + louo).exit_code, 0);
  const nlohmann::json lj = testing::ReadJsonFile(louo);
  EXPECT_TRUE(lj["ratios"]["pooled_others"].is_number());
  EXPECT_TRUE(lj["ratios"]["single_other"].is_number());
  EXPECT_EQ(lj["operators"].size(), 2u);

  // Bad input: one line, non-zero, nothing written.
  for (const std::string& arguments :
       {"louo --data " + data + " --operators 7 --out " + (dir / "x.json").string(),
        "fingerprint --data " + data + " --habits " + f + " --out " + (dir / "x.json").string(),
        "multistep --data " + data + " --dynamics " + f + " --horizons 0 --out " + (dir / "x.json").string()}) {
    const Result r = RunHpn(arguments);
    EXPECT_NE(r.exit_code, 0) << arguments;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

// The three pixel studies at --quick size with one corpus folder: the first renders,
// the next two read what it rendered (same world, same rendering).
TEST(ReadoutsCli, PixelStudiesShareTheirRenderedCorpus) {
  testing::TempDir dir;
  const std::string corpora = (dir / "corpora").string(), size = " --quick --epochs 4 --seeds 0 -q --work-dir " + corpora;
  const std::string intervene = (dir / "pi.json").string();
  const Result i = RunHpn("pixel intervene" + size + " --no-baselines --appearance-weights 0,1 --out " + intervene);
  ASSERT_EQ(i.exit_code, 0) << i.out;
  const std::filesystem::path corpus = dir / "corpora" / "pixels_seed0.h5";
  ASSERT_TRUE(std::filesystem::exists(corpus));
  const auto rendered_at = std::filesystem::last_write_time(corpus);
  const nlohmann::json ij = testing::ReadJsonFile(intervene);
  for (const char* key : {"wrong_action", "appearance", "second_camera"}) EXPECT_TRUE(ij["ratios"][key].is_number()) << key;
  EXPECT_FALSE(ij.contains("baselines"));
  EXPECT_EQ(ij["config"]["training"]["epochs"], 4);
  for (const char* w : {"0", "1"}) {
    EXPECT_TRUE(ij["appearance_curve"][w]["encoder_appearance_share"].is_number()) << w;
    EXPECT_TRUE(ij["appearance_curve"][w]["ratios"]["wrong_action"].is_number()) << w;
  }
  // The curve's weight-0 point is the report's own model (training.appearance_weight is 0).
  EXPECT_EQ(ij["appearance_curve"]["0"]["ratios"]["wrong_action"], ij["ratios"]["wrong_action"]);

  const std::string multistep = (dir / "pm.json").string(), adapt = (dir / "pa.json").string();
  ASSERT_EQ(RunHpn("pixel multistep" + size + " --horizons 1,3 --out " + multistep).exit_code, 0);
  EXPECT_TRUE(testing::ReadJsonFile(multistep)["ratios"]["wrong_action"]["3"].is_number());
  const Result a = RunHpn("pixel adapt" + size + " --shots 8,16 --adapt-steps 10 --out " + adapt);
  ASSERT_EQ(a.exit_code, 0) << a.out;
  const nlohmann::json aj = testing::ReadJsonFile(adapt);
  for (const char* regime : {"freeze", "finetune", "scratch"}) {
    EXPECT_TRUE(aj["next_joint_mse"][regime]["16"].is_number()) << regime;
  }
  const std::string score = (dir / "ps.json").string();
  const Result sc = RunHpn("pixel score" + size + " --trials 8 --candidates 4 --out " + score);
  ASSERT_EQ(sc.exit_code, 0) << sc.out;
  const nlohmann::json sj = testing::ReadJsonFile(score);
  for (const char* physics : {"pixel", "proprio"}) {
    EXPECT_EQ(sj[physics]["num_trials"], 8) << physics;
    EXPECT_TRUE(sj[physics]["mass_gt"]["correct_habit"].is_number()) << physics;
  }
  EXPECT_EQ(std::filesystem::last_write_time(corpus), rendered_at);  // read again, not rendered again

  // Bad input: one line naming the flag, exit 2, nothing written.
  for (const auto& [arguments, flag] : std::vector<std::pair<std::string, std::string>>{
           {"pixel intervene --quick --motion-quantile 0.99", "--motion-quantile"},
           {"pixel multistep --quick --horizons 0", "--horizons"},
           {"pixel adapt --quick --shots 1", "--shots"},
           {"pixel adapt --quick --adaptation-operators 4", "--adaptation-operators"},
           {"pixel intervene --quick --appearance-weights 0,-1", "--appearance-weights"},
           {"pixel render", "render"}}) {
    const Result r = RunHpn(arguments + " --out " + (dir / "x.json").string());
    EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.out;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
    EXPECT_NE(r.out.find(flag), std::string::npos) << arguments << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

// The pixel studies run on any world with a camera scene: on stack the scene renders the
// whole z (arm, gripper, cubes) and the models read the arm's 7 joint angles.
TEST(ReadoutsCli, PixelStudiesRunOnTheStackWorld) {
  testing::TempDir dir;
  const std::string size = " --world stack --quick --operators 3 --tasks 1 --steps 40 --epochs 3 --seeds 0 -q --work-dir " +
                           (dir / "corpora").string();
  const std::string intervene = (dir / "pi.json").string(), multistep = (dir / "pm.json").string(),
                    adapt = (dir / "pa.json").string(), score = (dir / "ps.json").string();
  const Result i = RunHpn("pixel intervene" + size + " --no-baselines --out " + intervene);
  ASSERT_EQ(i.exit_code, 0) << i.out;
  const nlohmann::json ij = testing::ReadJsonFile(intervene);
  EXPECT_EQ(ij["config"]["world"]["name"], "stack");
  for (const char* key : {"wrong_action", "appearance", "second_camera"}) EXPECT_TRUE(ij["ratios"][key].is_number()) << key;
  EXPECT_TRUE(ij["next_joint_mse"]["oracle"].is_number());
  ASSERT_EQ(RunHpn("pixel multistep" + size + " --horizons 1,3 --out " + multistep).exit_code, 0);
  EXPECT_TRUE(testing::ReadJsonFile(multistep)["oracle"]["ratios"]["wrong_action"]["3"].is_number());
  const Result a = RunHpn("pixel adapt" + size + " --shots 2 --adapt-steps 5 --adaptation-operators 1 --out " + adapt);
  ASSERT_EQ(a.exit_code, 0) << a.out;
  EXPECT_TRUE(testing::ReadJsonFile(adapt)["next_joint_mse"]["freeze"]["2"].is_number());
  const Result sc = RunHpn("pixel score" + size + " --trials 6 --candidates 4 --out " + score);
  ASSERT_EQ(sc.exit_code, 0) << sc.out;
  EXPECT_EQ(testing::ReadJsonFile(score)["pixel"]["num_trials"], 6);
  // A world without a scene is refused before any work.
  const Result none = RunHpn("pixel intervene --world robomimic --quick --out " + (dir / "x.json").string());
  EXPECT_EQ(none.exit_code, 2) << none.out;
  EXPECT_EQ(CountLines(none.out), 1u) << none.out;
}

// hpn pixel train writes a model file (same seed, same bytes) that hpn pixel eval reads
// on the held-out camera; bad input is one line naming the flag.
TEST(ReadoutsCli, PixelTrainWritesAModelFileThatEvalReads) {
  testing::TempDir dir;
  const std::string data = (dir / "px.h5").string(), plain = (dir / "plain.h5").string();
  ASSERT_EQ(RunHpn("generate --seed 1 --operators 2 --tasks 1 --episodes 2 --steps 30 --render cam0,cam1 "
                   "--image-size 16 -q --out " + data).exit_code, 0);
  ASSERT_EQ(RunHpn("generate --seed 1 --operators 2 --tasks 1 --episodes 2 --steps 30 -q --out " + plain).exit_code, 0);
  // Trained on the first repetition of every (operator, task) pair, read on the second.
  const std::string train = "pixel train --data " + data + " --episodes 0-1 --channels 4,8,8 --latent 8 --epochs 3 "
                            "--batch-size 16 --appearance-weight 0.5 --seed 2 -q --out ";
  const std::string model = (dir / "m.json").string(), again = (dir / "m2.json").string();
  const Result t = RunHpn(train + model);
  ASSERT_EQ(t.exit_code, 0) << t.out;
  ASSERT_EQ(RunHpn(train + again).exit_code, 0);
  EXPECT_EQ(testing::ReadBytes(model), testing::ReadBytes(again));
  const nlohmann::json mj = testing::ReadJsonFile(model);
  EXPECT_EQ(mj["hpn_model"], "pixel");
  EXPECT_EQ(mj["pixel_training"]["appearance_weight"], 0.5);
  EXPECT_EQ(mj["training"]["config"]["camera"], "cam0");
  EXPECT_EQ(mj["training"]["config"]["episodes"], "0-1");

  // Same seed, same report; another seed shuffles (and redraws c) differently but reads
  // the same frames with the same actions.
  const std::string eval = "pixel eval --model " + model + " --data " + data + " --episodes 2,3 --camera cam1 --appearance -q --out ";
  const std::string report = (dir / "e.json").string(), same = (dir / "e2.json").string(), other = (dir / "e3.json").string();
  const Result e = RunHpn(eval + report);
  ASSERT_EQ(e.exit_code, 0) << e.out;
  ASSERT_EQ(RunHpn(eval + same).exit_code, 0);
  ASSERT_EQ(RunHpn(eval + other + " --seed 1").exit_code, 0);
  EXPECT_EQ(testing::ReadBytes(report), testing::ReadBytes(same));
  const nlohmann::json ej = testing::ReadJsonFile(report), oj = testing::ReadJsonFile(other);
  EXPECT_EQ(ej["hpn_format"], "hpn.report.pixel_eval");
  EXPECT_EQ(ej["next_joint_mse"]["clean"], oj["next_joint_mse"]["clean"]);
  EXPECT_NE(ej["next_joint_mse"]["wrong_action"], oj["next_joint_mse"]["wrong_action"]);
  EXPECT_NE(ej["next_joint_mse"]["appearance"], oj["next_joint_mse"]["appearance"]);
  EXPECT_GT(ej["evaluated_samples"].get<int64_t>(), 1);
  EXPECT_LT(ej["evaluated_samples"].get<int64_t>(), ej["all_samples"].get<int64_t>());  // the motion filter

  for (const auto& [arguments, flag] : std::vector<std::pair<std::string, std::string>>{
           {"pixel train --data " + plain, "--data"},
           {"pixel train --data " + data + " --channels 4,8", "--channels"},
           {"pixel train --data " + data + " --camera cam7", "--camera"},
           {"pixel train --data " + data + " --episodes 3-9", "--episodes"},
           {"pixel eval --model " + data + " --data " + data, "--model"},
           {"pixel eval --model " + model + " --data " + plain, "--data"},
           {"pixel train --data " + data + " --appearance-weight 1 --nuisance-scale 3", "--nuisance-scale"},
           {"pixel eval --model " + model + " --data " + data + " --nuisance-scale 0.5", "--nuisance-scale"}}) {
    const Result r = RunHpn(arguments + " --out " + (dir / "x.json").string());
    EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.out;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
    EXPECT_NE(r.out.find(flag), std::string::npos) << arguments << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

}  // namespace
}  // namespace hpn
