// Every notebook's --quick mode on its quick world: it runs, its report keys are there,
// and its qualitative outcome holds (docs/method.md §3, §5).
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "hpn/studies/outcomes.h"
#include "test_util.h"

namespace hpn {
namespace {

// Runs notebooks_cpp/<name> --quick --out DIR and returns DIR/report.json, after checking
// it against its report kind's JSON Schema in docs/schemas/.
nlohmann::json RunQuick(const std::string& name, const testing::TempDir& dir) {
  const testing::Result run = testing::RunCommand(std::string(HPN_NOTEBOOK_DIR) + "/" + name +
                                                  " --quick --seed 0 --out " + (dir / name).string());
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_TRUE(std::filesystem::exists(dir / name / "report.md"));
  const std::string report = (dir / name / "report.json").string();
  const testing::Result schema = testing::RunCommand(std::string(HPN_DEBIAN_PYTHON) + " " + HPN_SOURCE_DIR +
                                                     "/tests/validate_reports.py " + HPN_SOURCE_DIR + "/docs/schemas " +
                                                     report);
  EXPECT_EQ(schema.exit_code, 0) << schema.out;
  return testing::ReadJsonFile(report);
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
  EXPECT_TRUE(r["config"]["world"]["f"].is_object());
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

TEST(Notebooks, PixelNuisanceWrongActionsOutweighANewNuisance) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("pixel_nuisance", dir);
  EXPECT_GT(r["ratios"]["wrong_action"].get<double>(), 1.0);
  // Paired: a new c moves the prediction less than shuffled actions do.
  EXPECT_LT(r["sensitivity"]["appearance"].get<double>(), r["sensitivity"]["wrong_action"].get<double>());
  EXPECT_TRUE(r["outcome"]["appearance_moves_prediction_less_than_wrong_action"].get<bool>());
  EXPECT_TRUE(r["std"]["ratios"]["second_camera"].is_number());
  EXPECT_GT(r["next_joint_mse"]["clean"].get<double>(), r["next_joint_mse"]["oracle"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "pixel_nuisance" / "frames.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pixel_nuisance" / "corpora"));
  // The baselines: latent consistency alone reads the action less than the joint-primary
  // model; a new c moves more of the entangled predictor's frozen encoding than of the
  // joint-primary model's (measured at --quick: 1.01 vs 3.1; 1.64 vs 0.54).
  const nlohmann::json& b = r["baselines"];
  EXPECT_LT(b["latent_only"]["ratios"]["wrong_action"].get<double>(), r["ratios"]["wrong_action"].get<double>());
  EXPECT_GT(b["entangled"]["encoder_appearance_share"].get<double>(), r["encoder_appearance_share"].get<double>());
  EXPECT_TRUE(r["baseline_outcome"]["latent_only_less_action_sensitive"].get<bool>());
  EXPECT_TRUE(r["baseline_outcome"]["entangled_more_appearance_sensitive"].get<bool>());
  EXPECT_DOUBLE_EQ(b["entangled"]["latent_spread_over_initial"].get<double>(), 1.0);  // its Enc is frozen
  EXPECT_TRUE(std::filesystem::exists(dir / "pixel_nuisance" / "models_appearance.svg"));
  // The appearance-consistency term at w = 100 leaves less of Enc's variation to c than
  // no term (measured at --quick, seeds 0-1: share 0.27 at w = 0, 0.08 at w = 100).
  const nlohmann::json& curve = r["appearance_curve"];
  EXPECT_LT(curve["100"]["encoder_appearance_share"].get<double>(), curve["0"]["encoder_appearance_share"].get<double>());
  EXPECT_EQ(r["appearance_curve_outcome"]["best_weight"].get<double>(), 100.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "pixel_nuisance" / "appearance_curve_share.svg"));
}

// At every horizon the wrong action sequence raises the error more than a new c does.
// (Whether the ratio also grows with H is the notebook's outcome, not asserted here: at
// --quick it falls, 3.1 / 2.4 / 2.0, as the small model's own error compounds.)
TEST(Notebooks, PixelMultistepWrongActionsOutweighANewNuisanceAtEveryHorizon) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("pixel_multistep", dir);
  for (const char* h : {"1", "5", "10"}) {
    const double wrong = r["ratios"]["wrong_action"][h].get<double>();
    const double appearance = r["ratios"]["appearance"][h].get<double>();
    EXPECT_GT(wrong, 1.0) << "H " << h;
    EXPECT_LT(std::abs(appearance - 1.0), std::abs(wrong - 1.0)) << "H " << h;
    EXPECT_GT(r["windows"][h].get<int64_t>(), 10) << "H " << h;
  }
  EXPECT_TRUE(r["outcome"]["wrong_action_above_appearance"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir / "pixel_multistep" / "ratios.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pixel_multistep" / "corpora"));
}

// With l_phys read through the pixel model from rendered candidates, the correct habit
// prior still beats a wrong operator's and raises the mass on the true past.
TEST(Notebooks, PixelScoringHabitsStillRankPastsFromPixels) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("pixel_scoring", dir);
  EXPECT_GT(r["pixel"]["win_rate"].get<double>(), 0.5);
  EXPECT_GT(r["pixel"]["mass_lift"].get<double>(), 0.0);
  EXPECT_GT(r["pixel_noise_sigma"].get<double>(), r["proprio_noise_sigma"].get<double>());
  // The same trials and candidate sets under both physics factors: what depends on the
  // candidates and f alone agrees.
  EXPECT_EQ(r["pixel"]["num_trials"], r["proprio"]["num_trials"]);
  EXPECT_DOUBLE_EQ(r["pixel"]["gt_feasible"].get<double>(), r["proprio"]["gt_feasible"].get<double>());
  EXPECT_DOUBLE_EQ(r["pixel"]["effective_chance"].get<double>(), r["proprio"]["effective_chance"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "pixel_scoring" / "mass.svg"));
}

// Freezing Enc and probe and adapting delta beats training from scratch at the smallest N.
TEST(Notebooks, PixelAdaptationFreezeBeatsScratchAtLowN) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("pixel_adaptation", dir);
  const nlohmann::json& mse = r["next_joint_mse"];
  EXPECT_LT(mse["freeze"]["16"].get<double>(), mse["scratch"]["16"].get<double>());
  EXPECT_TRUE(r["outcome"]["freeze_beats_scratch_at_smallest_n"].get<bool>());
  EXPECT_GT(mse["scratch"]["16"].get<double>(), mse["oracle"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "pixel_adaptation" / "low_shot.svg"));
}

TEST(Notebooks, FlowToysOtcfmBeatsIcfmWithFewerEvaluations) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("flow_toys", dir);
  EXPECT_LE(r["w2"]["otcfm"].get<double>(), r["w2"]["icfm"].get<double>());
  EXPECT_LT(r["nfe"]["otcfm"].get<double>(), r["nfe"]["icfm"].get<double>());
  EXPECT_TRUE(r["std"]["w2"]["otcfm"].is_number());
  EXPECT_TRUE(std::filesystem::exists(dir / "flow_toys" / "trajectories.svg"));
}

TEST(Notebooks, LouoPooledOthersBelowSelfBelowSingleOther) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("louo", dir);
  EXPECT_LT(r["ratios"]["pooled_others"].get<double>(), 1.0);
  EXPECT_LT(r["ratios"]["pooled_others"].get<double>(), r["ratios"]["single_other"].get<double>());
  EXPECT_TRUE(r["std"]["ratios"]["single_other"].is_number());
}

// A task never seen costs both factors: f's error grows and its feasible set stops
// covering the truth (the calibration guard's case), and the habit ranks pasts less well.
TEST(Notebooks, CrossTaskAHeldOutTaskCostsPhysicsAndHabit) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("cross_task", dir);
  EXPECT_GT(r["physics_mse_ratio"].get<double>(), 1.0);
  EXPECT_LT(r["gt_feasible_held_out"].get<double>(), r["gt_feasible_in_task"].get<double>());
  EXPECT_GT(r["habit_mse_ratio"].get<double>(), 1.0);
  EXPECT_LT(r["win_rate_held_out"].get<double>(), r["win_rate_in_task"].get<double>());
  EXPECT_GT(r["win_rate_in_task"].get<double>(), 0.5);
  EXPECT_EQ(r["per_seed"][0]["tasks"].size(), 2u);
  EXPECT_FALSE(r.contains("tasks"));  // task j of one world is not task j of another
  EXPECT_EQ(r["std_over"], "pipeline");
  EXPECT_EQ(r["outcome"]["level"], hpn::studies::CrossTaskHabitOutcome(r).level);
  EXPECT_TRUE(std::filesystem::exists(dir / "cross_task" / "tasks.csv"));
}

// arm7's distinct habits leave their mark at matched (z, u): S / H and the 1-NN accuracy
// above their null (operators permuted within tasks), the paper's S >~ H.
TEST(Notebooks, MatchedStateOperatorInformationSurvivesMatching) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("matched_state", dir);
  EXPECT_GT(r["excess_s_over_h"].get<double>(), 1.2);
  EXPECT_GT(r["excess_accuracy"].get<double>(), 0.1);
  EXPECT_GT(r["matched_transitions"].get<double>(), 0.0);
  EXPECT_EQ(r["outcome"]["level"], "strong");
  EXPECT_EQ(r["std_over"], "pipeline");
  EXPECT_TRUE(std::filesystem::exists(dir / "matched_state" / "radii.csv"));
}

// Every habit density on the quick world: at lambda = 0 every prior is physics alone
// (all tie: win rate 1/2, no lift); at lambda = 1 the correct operator's prior beats a
// wrong one and lifts the mass on the true past, whichever the density.
TEST(Notebooks, HabitDensitiesEachCorrectPriorBeatsAWrongOne) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("habit_densities", dir);
  for (const char* density : {"gaussian", "mixture", "flow"}) {
    const nlohmann::json& d = r["densities"][density];
    EXPECT_DOUBLE_EQ(d["lambda"]["0"]["win_rate"].get<double>(), 0.5) << density;
    EXPECT_DOUBLE_EQ(d["lambda"]["0"]["mass_lift"].get<double>(), 0.0) << density;
    EXPECT_GT(d["lambda"]["1"]["win_rate"].get<double>(), 0.5) << density;
    EXPECT_GT(d["lambda"]["1"]["mass_lift"].get<double>(), 0.0) << density;
    EXPECT_GT(d["operator_id_top1"].get<double>(), 1.0 / 4) << density;  // 4 operators on the quick world
    EXPECT_GT(d["candidates_per_second"].get<double>(), 0.0) << density;
    EXPECT_EQ(d["std_over"], "pipeline");
  }
  EXPECT_EQ(r["config"]["densities"].size(), 3u);
  EXPECT_EQ(r["mixture_curves"]["components"].size(), 4u);
  EXPECT_TRUE(r["mixture_curves"]["std"]["min_sigma"]["0.01"]["win_rate"].is_number());
  EXPECT_TRUE(r["outcome"]["best_density"].is_string());
  EXPECT_TRUE(std::filesystem::exists(dir / "habit_densities" / "win_rate.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "habit_densities" / "lambda_curves.csv"));
}

TEST(Notebooks, FingerprintAboveMajorityScrambleBelow) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("fingerprint", dir);
  EXPECT_GT(r["accuracy"].get<double>(), r["majority"].get<double>());
  EXPECT_LT(r["scramble"].get<double>(), r["majority"].get<double>());
}

// The sweep over the ambiguity scale: five scales and neighbours, each a seeded report
// over three pipeline seeds; the correct habit lifts the true past at s = 1; the
// neighbours' candidates lie inside F (their effective chance is 1 / set size).
TEST(Notebooks, ReverseScoringSweepsTheAmbiguityScale) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("reverse_scoring", dir);
  EXPECT_EQ(r["hpn_format"], "hpn.report.ambiguity_sweep");
  EXPECT_EQ(r["std_over"], "pipeline");
  ASSERT_EQ(r["scales"].size(), 5u);
  for (const std::string s : {"0.25", "0.5", "1", "2", "4"}) {
    const nlohmann::json& e = r["sweep"][s];
    EXPECT_EQ(e["num_seeds"], 3) << s;
    EXPECT_TRUE(e["std"]["mass_lift"].is_number()) << s;
    EXPECT_EQ(e["config"]["ambiguity_scale"].get<double>(), std::stod(s));
  }
  // The radius is the scale times one step of motion: proportional across the sweep.
  EXPECT_NEAR(r["sweep"]["4"]["config"]["ambiguity_radius"][0].get<double>(),
              16 * r["sweep"]["0.25"]["config"]["ambiguity_radius"][0].get<double>(), 1e-12);
  const nlohmann::json& main = r["sweep"]["1"];
  EXPECT_GT(main["mass_gt"]["correct_habit"].get<double>(), main["mass_gt"]["physics_only"].get<double>());
  EXPECT_EQ(main["win_matrix"].size(), 4u);
  // Pipelines are independent: the intervals draw them before their episodes.
  EXPECT_NE(main["intervals"]["method"].get<std::string>().find("runs, then"), std::string::npos);
  // The outcome word follows from the intervals at s = 1.
  const bool win_above_half = main["intervals"]["win_rate_above_half"].get<bool>();
  const bool specific_above_zero = main["intervals"]["habit_specific_lift"][0].get<double>() > 0.0;
  EXPECT_EQ(r["outcome"]["level"], win_above_half && specific_above_zero ? "strong"
                                   : win_above_half                      ? "partial"
                                                                         : "weak");
  const nlohmann::json& n = r["neighbours"];
  // (up to the rounding of a batched against a single evaluation at F's border)
  EXPECT_NEAR(n["by_generator"]["neighbours"]["effective_chance"].get<double>(),
              n["by_generator"]["neighbours"]["top1"]["chance"].get<double>(), 0.01);
  EXPECT_TRUE(std::filesystem::exists(dir / "reverse_scoring" / "ambiguity_sweep.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "reverse_scoring" / "win_matrix.svg"));
}

TEST(Notebooks, LowShotFreezeAtMostScratchAtFiveShots) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("low_shot_adaptation", dir);
  for (const char* regime : {"freeze", "finetune", "scratch"}) {
    EXPECT_TRUE(r["heldout_mse"][regime]["5"].is_number()) << regime;
    EXPECT_TRUE(r["std"]["heldout_mse"][regime]["64"].is_number()) << regime;
  }
  EXPECT_LE(r["heldout_mse"]["freeze"]["5"].get<double>(), r["heldout_mse"]["scratch"]["5"].get<double>());
}

TEST(Notebooks, CorruptedAdaptationFreezeCleanerThanFinetune) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("corrupted_adaptation", dir);
  for (const char* n : {"16", "64"}) {
    EXPECT_LT(r["clean_physics_mse"]["freeze"][n].get<double>(), r["clean_physics_mse"]["finetune"][n].get<double>()) << n;
  }
  EXPECT_TRUE(r["outcome"]["freeze_cleaner_at_every_n"].get<bool>());
}

TEST(Notebooks, FlowPhysicsNeedsTheActions) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("flow_physics", dir);
  EXPECT_GT(r["ratios"]["cfm_shuffle"].get<double>(), 5.0);
  for (const char* regime : {"freeze", "scratch"}) {
    EXPECT_TRUE(r["shots"]["5"][regime]["next_state_mse"].is_number()) << regime;
    EXPECT_TRUE(r["shots"]["50"][regime]["heldout_log_density"].is_number()) << regime;
  }
  EXPECT_TRUE(r["true_actions"]["next_state_mse"].is_number());
}

TEST(Notebooks, CommandInterfaceCoarserIsWorse) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("command_interface", dir);
  EXPECT_LT(r["heldout_mse"]["oracle"].get<double>(), r["heldout_mse"]["coarse"].get<double>());
  EXPECT_LT(r["physics_with_true_actions"].get<double>(), r["heldout_mse"]["oracle"].get<double>());
}

TEST(Notebooks, HingeSweepOverHardLosesTransfer) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("hinge_sweep", dir);
  const nlohmann::json& s = r["settings"];
  EXPECT_LT(s["over-hard"]["freeze_gain"].get<double>(), s["moderate"]["freeze_gain"].get<double>());
  EXPECT_GT(s["moderate"]["shuffle_ratio"].get<double>(), 1.0);
  EXPECT_TRUE(r["std"]["settings"]["off"]["freeze_gain"].is_number());
}

// The ladder reads the sibling reports: with none it says they are missing; after the
// studies ran, every rung has an outcome.
TEST(Notebooks, StackKernelReadsTheActionAndFreezeLeadsAtLowN) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("stack_kernel", dir);
  EXPECT_GT(r["stack"]["ratios"]["mix"].get<double>(), 1.0);
  const nlohmann::json& spread = r["stack"]["predictive_spread"];
  EXPECT_GT(spread["habit_mixture"].get<double>(), spread["idle"].get<double>());
  EXPECT_GE(spread["true_action"].get<double>(), spread["idle"].get<double>());
  EXPECT_TRUE(r["arm7"]["predictive_spread"]["idle"].is_number());
  EXPECT_LT(r["one_step_mse"]["freeze"]["16"].get<double>(), r["one_step_mse"]["scratch"]["16"].get<double>());
  EXPECT_EQ(r["std_over"], "pipeline");
  EXPECT_TRUE(std::filesystem::exists(dir / "stack_kernel" / "rollout.svg"));
}

TEST(Notebooks, StackClosedLoopScriptedCeilingStacks) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("stack_closed_loop", dir);
  EXPECT_GE(r["ceiling"]["success_rate"].get<double>(), 0.5);
  for (const char* variant : {"clean", "ax2"}) {
    for (const char* regime : {"freeze", "finetune", "scratch"}) {
      EXPECT_TRUE(r["regimes"][variant][regime]["success_rate"].is_number()) << variant << " " << regime;
    }
  }
  EXPECT_EQ(r["per_seed"][0]["regimes"]["clean"]["freeze"]["records"].size(), 4u);
  EXPECT_FALSE(r["regimes"]["clean"]["freeze"].contains("records"));
  EXPECT_LE(r["freeze_beats_scratch"]["clean"].get<int>(), 2);
}

// A controller that never reads f is unchanged, bit for bit, when f is scrambled.
TEST(Notebooks, HostBoundaryCloneIgnoresAScrambledKernel) {
  testing::TempDir dir;
  const nlohmann::json r = RunQuick("host_boundary", dir);
  const nlohmann::json& c = r["controllers"];
  EXPECT_EQ(c["clone"]["tracking_ratio"].get<double>(), 1.0);
  EXPECT_EQ(c["clone"]["intact"]["tracking_error"], c["clone"]["scrambled"]["tracking_error"]);
  EXPECT_GT(c["freeze_g"]["tracking_ratio"].get<double>(), 1.0);
  EXPECT_GT(c["planner"]["tracking_ratio"].get<double>(), 1.0);
}

TEST(Notebooks, LadderSummarisesEveryStudy) {
  testing::TempDir dir;
  EXPECT_EQ(RunQuick("ladder", dir)["missing"].get<int>(), 16);
  for (const char* study : {"interventions", "multistep", "louo", "cross_task", "matched_state", "fingerprint",
                            "reverse_scoring", "low_shot_adaptation", "corrupted_adaptation", "command_interface",
                            "hinge_sweep", "flow_toys", "flow_physics"}) {
    RunQuick(study, dir);
  }
  const nlohmann::json r = RunQuick("ladder", dir);
  EXPECT_EQ(r["missing"].get<int>(), 0);
  ASSERT_EQ(r["rungs"].size(), 16u);
  for (const nlohmann::json& rung : r["rungs"]) {
    const std::string outcome = rung["outcome"];
    EXPECT_TRUE(outcome == "strong" || outcome == "partial" || outcome == "weak" || outcome == "opposite") << rung.dump();
  }
  // The ladder's outcome is the study's own, by the one rule (hpn/studies/outcomes.h).
  const nlohmann::json interventions = testing::ReadJsonFile(dir / "interventions" / "report.json");
  EXPECT_EQ(r["rungs"][0]["outcome"], interventions["outcome"]["level"]);
  EXPECT_EQ(r["rungs"][0]["outcome"], hpn::studies::ShuffleRatioOutcome(interventions).level);
  const nlohmann::json scoring = testing::ReadJsonFile(dir / "reverse_scoring" / "report.json");
  for (const nlohmann::json& rung : r["rungs"]) {
    if (rung["study"] == "reverse_scoring") {
      EXPECT_EQ(rung["outcome"], scoring["outcome"]["level"]);
    }
  }
  // A report in another world's folder that was written for the distinct world is stale,
  // not read as that world's.
  std::filesystem::create_directories(dir / "subtle");
  std::filesystem::copy(dir / "interventions", dir / "subtle" / "interventions");
  const nlohmann::json again = RunQuick("ladder", dir);
  EXPECT_EQ(again["rungs"][0]["worlds"]["subtle"]["outcome"], "stale");
  EXPECT_EQ(again["rungs"][0]["worlds"]["droid-like"]["outcome"], "missing");
  EXPECT_EQ(again["rungs"][0]["worlds"]["distinct"]["outcome"], r["rungs"][0]["outcome"]);
}

TEST(Notebooks, BadArgumentsAreOneLine) {
  for (const char* bad : {"--frobnicate", "--world moon", "--world stack --habit-preset subtle", "--preset lunar"}) {
    const testing::Result r = testing::RunCommand(std::string(HPN_NOTEBOOK_DIR) + "/interventions " + bad);
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_EQ(testing::CountLines(r.out), 1u) << bad << ": " << r.out;
  }
  // A notebook with worlds of its own refuses the world flags rather than ignore them.
  testing::TempDir dir;
  for (const char* notebook : {"stack_kernel", "flow_toys"}) {
    const testing::Result r = testing::RunCommand(std::string(HPN_NOTEBOOK_DIR) + "/" + notebook +
                                                  " --quick --habit-preset subtle --out " + (dir / notebook).string());
    EXPECT_NE(r.exit_code, 0) << notebook;
    EXPECT_EQ(testing::CountLines(r.out), 1u) << notebook << ": " << r.out;
    EXPECT_NE(r.out.find("takes no --world"), std::string::npos) << r.out;
  }
}

// --world names any registered world, as hpn generate's does: the interventions run on
// the stack world's quick corpus and its report says so.
TEST(Notebooks, WorldNamesARegisteredWorld) {
  testing::TempDir dir;
  const testing::Result run = testing::RunCommand(std::string(HPN_NOTEBOOK_DIR) +
                                                  "/interventions --quick --world stack --out " + (dir / "i").string());
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json r = testing::ReadJsonFile(dir / "i" / "report.json");
  EXPECT_EQ(r["world_variant"], "stack");
  EXPECT_EQ(r["config"]["world"]["world"], "stack");
  EXPECT_GT(r["ratios"]["shuffle"].get<double>(), 1.0);
  const testing::Result subtle = testing::RunCommand(std::string(HPN_NOTEBOOK_DIR) +
                                                     "/interventions --quick --habit-preset subtle --out " +
                                                     (dir / "s").string());
  ASSERT_EQ(subtle.exit_code, 0) << subtle.out;
  EXPECT_EQ(testing::ReadJsonFile(dir / "s" / "report.json")["world_variant"], "subtle");
  // droid-like's noise under distinct habits is neither preset: custom.
  const testing::Result mixed = testing::RunCommand(std::string(HPN_NOTEBOOK_DIR) +
                                                    "/interventions --quick --preset droid-like --habit-preset distinct "
                                                    "--out " + (dir / "m").string());
  ASSERT_EQ(mixed.exit_code, 0) << mixed.out;
  EXPECT_EQ(testing::ReadJsonFile(dir / "m" / "report.json")["world_variant"], "custom");
}

}  // namespace
}  // namespace hpn
