// Runs the hpn tool as a user would: exit codes, one-line errors, outputs.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::CountLines;
using testing::Result;
using testing::RunHpn;

constexpr const char* kSmall = "--operators 3 --tasks 2 --episodes 2 --steps 30";

TEST(Cli, GenerateThenInfoJson) {
  testing::TempDir dir;
  const std::string file = (dir / "d.h5").string();
  const Result gen = RunHpn(std::string("generate --world arm7 --seed 4 --out ") + file + " " + kSmall);
  ASSERT_EQ(gen.exit_code, 0) << gen.out;
  const Result info = RunHpn("info " + file + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["num_operators"], 3);
  EXPECT_EQ(j["num_tasks"], 2);
  EXPECT_EQ(j["num_episodes"], 12);
  EXPECT_EQ(j["num_transitions"], 360);
  EXPECT_EQ(j["seed"], 4);
}

TEST(Cli, GenerateIsByteReproducibleInBothFormats) {
  testing::TempDir dir;
  for (const std::string ext : {".h5", ".csv"}) {
    const std::string a = (dir / ("a" + ext)).string(), b = (dir / ("b" + ext)).string();
    ASSERT_EQ(RunHpn("generate --seed 9 --out " + a + " " + kSmall).exit_code, 0);
    ASSERT_EQ(RunHpn("generate --seed 9 --out " + b + " " + kSmall).exit_code, 0);
    EXPECT_EQ(testing::ReadBytes(a), testing::ReadBytes(b)) << ext;
  }
}

TEST(Cli, InfoTextListsOperatorsAndTasks) {
  testing::TempDir dir;
  const std::string file = (dir / "d.csv").string();
  ASSERT_EQ(RunHpn("generate --out " + file + " --command coarse " + kSmall).exit_code, 0);
  const Result info = RunHpn("info " + file);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(info.out.find("op2"), std::string::npos);
  EXPECT_NE(info.out.find("task1"), std::string::npos);
  EXPECT_NE(info.out.find("command level coarse"), std::string::npos);
}

// The main job end to end at a reduced size: the report's keys, and the habit prior's
// lift and win rate on the right side of physics alone and of chance.
TEST(Cli, DemoQuickWritesTheReportAndTheHabitPriorHelps) {
  testing::TempDir dir;
  const Result demo = RunHpn("demo --quick --epochs 30 --out-dir " + dir.path().string());
  ASSERT_EQ(demo.exit_code, 0) << demo.out;
  EXPECT_NE(demo.out.find("mass lift"), std::string::npos);
  const nlohmann::json r = testing::ReadJsonFile(dir / "report.json");
  for (const char* key : {"mass_gt", "mass_lift", "win_rate", "win_matrix", "top1", "gt_feasible", "operator_id_top1",
                          "ratios", "std", "per_seed", "seeds", "config", "hpn_format", "format_version"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  EXPECT_EQ(r["hpn_format"], "hpn.report.reverse_scoring");
  EXPECT_GT(r["mass_lift"].get<double>(), 0.0);
  EXPECT_GT(r["win_rate"].get<double>(), 0.5);
  EXPECT_GT(r["ratios"]["shuffle"].get<double>(), 1.0);
  for (const char* file : {"arm7.h5", "train.h5", "test.h5", "dynamics.json", "habits.json", "pooled_habits.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
}

TEST(Cli, EveryCommandHasHelp) {
  for (const std::string command :
       {"", "generate ", "info ", "demo ", "train ", "train dynamics ", "train habit ", "adapt ",
        "score ", "assign ", "past ", "flow ", "flow toy ", "flow train ", "flow sample ", "flow logp ",
        "flow physics ", "flow adapt ", "intervene ", "multistep ", "louo ", "fingerprint ", "rollout "}) {
    const Result r = RunHpn(command + "--help");
    EXPECT_EQ(r.exit_code, 0) << command << r.out;
    EXPECT_NE(r.out.find("usage: hpn"), std::string::npos) << command;
  }
}

// The stack world end to end: generate, info with success, adapt with --save-interface,
// and the saved interface (and the scripted ceiling) in closed loop.
TEST(Cli, StackGenerateAdaptSaveInterfaceRollout) {
  testing::TempDir dir;
  const std::string data = (dir / "s.h5").string(), f = (dir / "f.json").string(), g = (dir / "g.json").string();
  ASSERT_EQ(RunHpn("generate --world stack --seed 3 --operators 2 --tasks 1 --episodes 2 --steps 60 -q --out " + data)
                .exit_code, 0);
  const Result info = RunHpn("info " + data + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const nlohmann::json summary = nlohmann::json::parse(info.out);
  EXPECT_EQ(summary["world"], "stack");
  EXPECT_EQ(summary["state_dim"], 29);
  EXPECT_TRUE(summary["operators"][0]["success_rate"].is_number());
  EXPECT_NE(RunHpn("info " + data).out.find("success"), std::string::npos);
  ASSERT_EQ(RunHpn("train dynamics --data " + data + " --hidden 16 --epochs 2 -q --out " + f).exit_code, 0);
  const Result adapt = RunHpn("adapt --data " + data + " --dynamics " + f +
                              " --regime clone --shots 40 --operator 1 --epochs 3 -q --out " +
                              (dir / "a.json").string() + " --save-interface " + g);
  ASSERT_EQ(adapt.exit_code, 0) << adapt.out;
  const nlohmann::json interface = testing::ReadJsonFile(g);
  EXPECT_EQ(interface["hpn_model"], "interface");
  EXPECT_EQ(interface["training"]["world"], "stack");
  const std::string report = (dir / "r.json").string();
  const Result rollout = RunHpn("rollout --interface " + g + " --episodes 2 --seeds 0,1 --out " + report);
  ASSERT_EQ(rollout.exit_code, 0) << rollout.out;
  const nlohmann::json r = testing::ReadJsonFile(report);
  EXPECT_EQ(r["num_seeds"], 2);
  EXPECT_EQ(r["per_seed"][0]["records"].size(), 2u);
  EXPECT_EQ(r["per_seed"][0]["records"][0]["episode_id"].get<int64_t>() + 100000,
            r["per_seed"][1]["records"][0]["episode_id"].get<int64_t>());  // each seed its own episodes
  // Without --interface: the scripted ceiling on the default stack world.
  const Result ceiling = RunHpn("rollout --controller scripted --episodes 1 --seed 5 -q --out " + report);
  ASSERT_EQ(ceiling.exit_code, 0) << ceiling.out;
  EXPECT_EQ(testing::ReadJsonFile(report)["seeds"], nlohmann::json::array({5}));
  // Bad input: a dynamics file given as the interface, a missing interface.
  for (const std::string& bad : {"rollout --interface " + f + " --out " + report, "rollout --out " + report,
                                 "rollout --world arm7 --controller scripted --out " + report,
                                 "rollout --controller random --seed 1 --seeds 2,3 --out " + report}) {
    const Result r2 = RunHpn(bad);
    EXPECT_EQ(r2.exit_code, 2) << bad << r2.out;
    EXPECT_EQ(CountLines(r2.out), 1u) << bad << r2.out;
  }
}

// Reverse scoring runs on the stack world as on arm7: every generator's first guess and
// every bound come from the dataset, and the report carries the baselines.
TEST(Cli, DemoOnTheStackWorld) {
  testing::TempDir dir;
  const Result r = RunHpn("demo --world stack --quick --epochs 3 --trials 20 --candidates 8 -q --out-dir " +
                          (dir / "demo").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("hpn demo: stack"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "demo" / "stack.h5"));
  const nlohmann::json report = testing::ReadJsonFile(dir / "demo" / "report.json");
  EXPECT_EQ(report["world"]["world"], "stack");
  for (const char* key : {"mass_lift", "win_rate", "effective_chance", "physics_calibration", "operator_id_top1"}) {
    EXPECT_TRUE(report[key].is_number()) << key;
  }
}

TEST(Cli, ErrorsAreOneLineAndNonZero) {
  testing::TempDir dir;
  const std::string bad = (dir / "bad.h5").string();
  testing::WriteBytes(bad, "not hdf5 at all");
  for (const std::string& arguments : std::vector<std::string>{
           "info " + bad, "info " + (dir / "absent.csv").string(), "generate --out x.txt",
        "generate --world moon --out " + (dir / "m.h5").string(), "generate",
        "generate --out " + (dir / "y.h5").string() + " --operators 0", "frobnicate",
        "generate --out " + (dir / "z.h5").string() + " --command fine",
        "generate --world stack --mjcf " + bad + " --out " + (dir / "s.h5").string(),
        "generate --world arm7 --torque-noise 0.1 --out " + (dir / "s.h5").string()}) {
    const Result r = RunHpn(arguments);
    EXPECT_NE(r.exit_code, 0) << arguments;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
    EXPECT_NE(r.out.find("error"), std::string::npos) << arguments;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "y.h5"));
}

TEST(Cli, CorruptedFileErrorNamesTheFile) {
  testing::TempDir dir;
  const std::string bad = (dir / "bad.h5").string();
  testing::WriteBytes(bad, std::string(2048, '\0'));
  const Result r = RunHpn("info " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
}

// generate -> train f without operator 2 -> train g -> adapt to operator 2.
TEST(Cli, TrainAndAdaptEndToEnd) {
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), f = (dir / "f.json").string(),
                    g = (dir / "g.json").string();
  ASSERT_EQ(RunHpn("generate --seed 1 --out " + data + " " + kSmall).exit_code, 0);
  const Result train_f = RunHpn("train dynamics --data " + data + " --model residual --hidden 16,16 "
                                "--epochs 3 --exclude-operator 2 --seed 0 --out " + f);
  ASSERT_EQ(train_f.exit_code, 0) << train_f.out;
  EXPECT_NE(train_f.out.find("validation MSE"), std::string::npos);
  const Result train_g = RunHpn("train habit --data " + data + " --pooled --hidden 8 --epochs 2 "
                                "--quiet --out " + g);
  ASSERT_EQ(train_g.exit_code, 0) << train_g.out;
  EXPECT_TRUE(train_g.out.empty()) << train_g.out;
  const nlohmann::json model = nlohmann::json::parse(testing::ReadBytes(f));
  EXPECT_EQ(model["training"]["excluded_operator"], 2);
  EXPECT_EQ(model["training"]["seed"], 0);

  for (const std::string regime : {"freeze", "finetune", "scratch"}) {
    const std::string report = (dir / (regime + ".json")).string();
    const std::string adapt = "adapt --data " + data + " --dynamics " + f + " --regime " + regime +
                              " --shots 8 --operator 2 --epochs 20 --corrupt ax2 --command mid "
                              "--seed 3 --quiet --out ";
    const Result r = RunHpn(adapt + report);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(testing::ReadBytes(report));
    EXPECT_EQ(j["regime"], regime);
    EXPECT_EQ(j["shots"], 8);
    EXPECT_EQ(j["seed"], 3);
    EXPECT_EQ(j["config"]["corrupt"], "ax2");
    EXPECT_EQ(j["config"]["command_level"], "mid");
    EXPECT_GT(j["heldout_mse"].get<double>(), 0.0);
    EXPECT_GT(j["clean_physics_mse"].get<double>(), 0.0);
    // Same seed, same bytes.
    const std::string again = (dir / (regime + "_again.json")).string();
    ASSERT_EQ(RunHpn(adapt + again).exit_code, 0);
    EXPECT_EQ(testing::ReadBytes(report), testing::ReadBytes(again));
  }

  for (const std::string& bad : std::vector<std::string>{
           "adapt --data " + data + " --dynamics " + g + " --regime freeze --shots 8 --operator 2 "
           "--out " + (dir / "x.json").string(),
           "adapt --data " + data + " --dynamics " + f + " --regime thaw --shots 8 --operator 2 "
           "--out " + (dir / "x.json").string(),
           "adapt --data " + data + " --dynamics " + f + " --regime freeze --shots 0 --operator 2 "
           "--out " + (dir / "x.json").string(),
           "adapt --data " + data + " --dynamics " + f + " --regime freeze --shots 8 --operator 9 "
           "--out " + (dir / "x.json").string(),
           "train dynamics --data " + data + " --model quadratic --out " + (dir / "x.json").string(),
           "train dynamics --data " + data + " --hidden 16,x --out " + (dir / "x.json").string(),
           "train", "train policy"}) {
    const Result r = RunHpn(bad);
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_EQ(CountLines(r.out), 1u) << bad << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

TEST(Cli, ScoreWritesReportWithMeanStdAndTrialsCsv) {
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), f = (dir / "f.json").string(),
                    g = (dir / "g.json").string(), report = (dir / "r.json").string(),
                    csv = (dir / "t.csv").string();
  ASSERT_EQ(RunHpn("generate --seed 2 --out " + data + " " + kSmall).exit_code, 0);
  ASSERT_EQ(RunHpn("train dynamics --data " + data + " --hidden 16 --epochs 2 -q --out " + f).exit_code, 0);
  ASSERT_EQ(RunHpn("train habit --data " + data + " --hidden 8 --epochs 2 -q --out " + g).exit_code, 0);
  const Result r = RunHpn("score --data " + data + " --dynamics " + f + " --habits " + g +
                          " --candidates 8 --generators dataset,shuffled,other_operator,feasible "
                          "--trials 20 --seeds 0,1 --out " + report + " --trials-csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadBytes(report));
  for (const char* key : {"physics_only", "correct_habit", "wrong_habit"}) {
    EXPECT_TRUE(j["mass_gt"][key].is_number()) << key;
    EXPECT_TRUE(j["std"]["mass_gt"][key].is_number()) << key;
  }
  EXPECT_FALSE(j.contains("chance"));  // two chance levels, two names
  for (const char* key : {"mass_lift", "win_rate", "gt_feasible", "operator_id_top1", "operator_id_chance"}) {
    EXPECT_TRUE(j[key].is_number()) << key;
  }
  EXPECT_EQ(j["win_matrix"].size(), 3u);
  EXPECT_EQ(j["top1"]["chance"], 1.0 / 8);
  EXPECT_EQ(j["per_seed"].size(), 2u);
  EXPECT_EQ(j["config"]["num_candidates"], 8);
  EXPECT_EQ(CountLines(testing::ReadBytes(csv)), 1u + 2 * 20);

  const std::string assign = (dir / "a.json").string(), past = (dir / "p.json").string();
  ASSERT_EQ(RunHpn("assign --data " + data + " --habits " + g + " --known-counts -q --out " + assign)
                .exit_code, 0);
  const nlohmann::json a = nlohmann::json::parse(testing::ReadBytes(assign));
  EXPECT_EQ(a["weights"].size(), 12u);
  EXPECT_EQ(a["hard"].size(), 12u);
  EXPECT_TRUE(a["accuracy"].is_number());
  EXPECT_TRUE(a["ipopt"]["message"].is_string());
  EXPECT_TRUE(a["ipopt"]["termination"].is_string());
  ASSERT_EQ(RunHpn("past --data " + data + " --dynamics " + f + " --habits " + g +
                   " --map --feasible --trials 3 -q --out " + past).exit_code, 0);
  const nlohmann::json p = nlohmann::json::parse(testing::ReadBytes(past));
  EXPECT_EQ(p["trials"].size(), 3u);
  EXPECT_TRUE(p["map"]["converged"].is_number());
  EXPECT_TRUE(p["feasible"]["inside_feasible_set"].is_number());
  EXPECT_TRUE(p["trials"][0]["feasible"]["summary"]["message"].is_string());
  EXPECT_NE(RunHpn("past --data " + data + " --dynamics " + f + " --habits " + g + " --out " + past)
                .exit_code, 0);
  const Result bad = RunHpn("score --data " + data + " --dynamics " + f + " --habits " + g +
                            " --candidates 1 --out " + report);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(CountLines(bad.out), 1u) << bad.out;
}

}  // namespace
}  // namespace hpn
