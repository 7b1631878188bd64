// hpn/studies/pixel_studies.h: the nuisance readouts of docs/method.md §7 on rendered
// frames of any world with a camera scene (arm7 by default; stack), with the whole
// pipeline repeated per seed (world draw, rendering, split, every model's training, the
// interventions' draws). The pixel models read the world's pose (World::pose_dims: all
// of arm7's z, the stack arm's 7 joint angles) from frames; the scene renders the whole z.
//
// Per seed: the world's corpus rendered from cam0 and cam1 (cached in work_dir: a corpus
// whose world and rendering configuration match is read, not rendered again); a quarter
// of its episodes held out (each (operator, task) pair keeping one in training); the
// joint-primary pixel model trained on cam0's frames of the rest. The evaluated
// transitions are the held-out ones that pass that model's motion filter.
//
// RunPixelNuisanceStudy -- the next-joint MSE (`next_joint_mse.*`) under
//
//   clean                     cam0 frames, true actions
//   wrong_action              the actions shuffled among the evaluated transitions
//   appearance                the same states rendered again under freshly drawn c (do(c))
//   second_camera             cam1's frames (never trained on)
//   appearance_second_camera  cam1 under do(c)
//
// `ratios.*` are each over clean, but appearance_second_camera over second_camera (cam1
// under do(c) against cam1 as recorded), beside a proprioceptive oracle: hpn's
// f on the whole state trained on the same episodes, read on the pose, on the same
// transitions. Because the
// held-out frames' own c is as new to the model as a redrawn one, ratios.appearance is
// ~1 for any model; `sensitivity.*` is the evidence: how far the prediction itself moves
// under do(c) (or shuffled actions), paired per transition, over the clean error. The
// same readouts for the two baselines of pixel_baselines.h (`baselines.latent_only.*`,
// `baselines.entangled.*`), through their probes, and in their own latent space
// (`baselines.<b>.latent.*`: the error of z + T(z, a) against Enc(o')). With
// appearance_weights, the curve over the appearance-consistency weight
// (`appearance_curve.<w>.*`: the joint-primary model trained again at each weight, same
// seed and corpus, read out the same way).
//
// A positive appearance weight (training.appearance_weight or one of the curve's) renders
// the training states the motion filter keeps once more under freshly drawn c: the o~ of
// the appearance-consistency term.
//
// RunPixelMultistepStudy -- the joint-primary model unrolled over H steps from Enc(o_t)
// (held fixed), on windows of the held-out episodes starting at evaluated transitions:
// `multistep.ratios.{wrong_action, appearance}.<H>` (another window's action sequence;
// o_t under do(c)), their MSEs, and the oracle f unrolled on the same windows.
//
// RunPixelAdaptationStudy -- low-shot adaptation to held-out operators: the model
// pretrained on the other operators' episodes, then N cam0 transitions of the held-out
// operators (nested draws: every N's shots hold the smaller N's) under freeze (Enc and
// probe frozen, delta adapted), finetune and scratch; next-joint MSE on the held-out
// operators' other episodes, against zero-shot (the pretrained model as it is) and the
// oracle f.
//
// RunPixelScoringStudy -- reverse scoring with the physics factor read through the pixel
// model (studies/pixel_physics.h: each candidate past's state rendered, j_hat' from its
// frame and action, a Gaussian around it), beside the same trials scored with the
// proprioceptive f (`pixel.*`, `proprio.*`: mass on the true past per prior, lift,
// habit-specific lift, win rate). Candidates, habits g and the feasible set come from
// the proprioceptive models trained on the same episodes; only l_phys differs.
//
//   SeededRuns<PixelNuisanceRun> s = hpn::studies::RunPixelNuisanceStudy(PixelStudyOptions{}, context);
//   s.Mean([](const PixelNuisanceRun& r) { return r.ratios.wrong_action; });
#ifndef HPN_STUDIES_PIXEL_STUDIES_H_
#define HPN_STUDIES_PIXEL_STUDIES_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/internal/json_fields.h"
#include "hpn/models/model_training.h"
#include "hpn/models/pixels/pixel_baselines.h"
#include "hpn/models/pixels/pixel_model.h"
#include "hpn/models/pixels/rendered_observations.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"
#include "hpn/worlds/world.h"

namespace hpn::studies {

struct PixelStudyOptions {
  std::string world = "arm7";        // a registered world with a camera scene
  // Its options over its defaults; default: 2 episodes per (operator, task) (arm7: 8
  // operators x 4 tasks x 2 episodes x 120 steps).
  nlohmann::json world_options = {{"episodes_per_operator_task", 2}};
  models::RenderConfig rendering;    // default: cam0, cam1, 64 x 64, c redrawn every frame
  models::PixelTraining training;
  // The baselines' own training (kind is set per baseline); its defaults match
  // `training`'s network and budget, and Quick() keeps them matched.
  models::PixelBaselineTraining baseline;
  bool baselines = true;             // train and read out the two baselines (nuisance study)
  std::vector<double> appearance_weights;     // nuisance study: the curve over training.appearance_weight (empty: none)
  std::vector<int> horizons = {1, 5, 10};     // multistep study
  int max_windows = 2000;                     // per horizon, drawn without replacement
  std::vector<int> shots = {16, 32, 64, 128}; // adaptation study: N
  int adaptation_operators = 2;               // held out for adaptation, drawn per seed
  models::PixelAdaptation adaptation;         // steps, batch size, learning rate (regime per run)
  inference::ReverseScoringOptions scoring;   // scoring study: trials, candidates, lambda (seed per run)
  models::HabitTraining habit_training;       // scoring study: g per operator and pooled
  double test_fraction = 0.25;       // of the episodes, held out
  std::vector<uint64_t> seeds = {0, 1, 2};
  std::filesystem::path work_dir;    // the rendered corpora (pixels_seed<S>.h5) go here; empty: a temp folder

  PixelStudyOptions();
  // 32 x 32, the world's quick size with 2 episodes per (operator, task) (arm7: 16
  // episodes of 60 steps), a narrower network, fewer epochs: the tests' size.
  static PixelStudyOptions Quick(std::string world = "arm7");
  std::unique_ptr<worlds::World> MakeWorld() const;
  void Validate() const;
  nlohmann::json ToJson() const;
};

// The key of a weight's point in appearance_curve: the weight as written ("0", "0.1", "1").
std::string AppearanceCurveKey(double weight);

// The nuisance study's conditions, each a next-joint MSE or a ratio of two.
struct NuisanceRatios {
  double wrong_action = 0.0, appearance = 0.0, second_camera = 0.0;
  double appearance_second_camera = 0.0;  // over second_camera's

  HPN_JSON_FIELDS(NuisanceRatios, wrong_action, appearance, second_camera, appearance_second_camera)
};
// How far the prediction itself moves, paired per transition, over the clean error.
struct NuisanceSensitivity {
  double wrong_action = 0.0, appearance = 0.0, appearance_second_camera = 0.0;

  HPN_JSON_FIELDS(NuisanceSensitivity, wrong_action, appearance, appearance_second_camera)
};
struct NextJointMse {
  double clean = 0.0, wrong_action = 0.0, appearance = 0.0, second_camera = 0.0, appearance_second_camera = 0.0;
  std::optional<double> oracle;  // the joint-primary model's only: the proprioceptive f's

  static constexpr auto Fields() {
    using hpn::internal::JsonField, hpn::internal::WhenEmpty;
    using M = NextJointMse;
    return std::tuple{JsonField{"clean", &M::clean}, JsonField{"wrong_action", &M::wrong_action},
                      JsonField{"appearance", &M::appearance}, JsonField{"second_camera", &M::second_camera},
                      JsonField{"appearance_second_camera", &M::appearance_second_camera},
                      JsonField{"oracle", &M::oracle, WhenEmpty::kOmitted}};
  }
};
// One model's readouts (docs/method.md §7).
struct NuisanceReadout {
  NuisanceRatios ratios;
  NuisanceSensitivity sensitivity;
  NextJointMse next_joint_mse;

  HPN_JSON_FIELDS(NuisanceReadout, ratios, sensitivity, next_joint_mse)
};
// A baseline's readouts through its probe, and in its own latent space against Enc(o').
struct BaselineReadout : NuisanceReadout {
  double latent_wrong_action_ratio = 0.0;
  double latent_wrong_action_sensitivity = 0.0, latent_appearance_sensitivity = 0.0;
  double latent_mse_clean = 0.0;
  std::optional<double> encoder_appearance_share;  // none for a collapsed encoder
  double latent_spread = 0.0, latent_spread_over_initial = 0.0;
  double latent_effective_dims = 0.0, initial_latent_effective_dims = 0.0;
  double probe_train_mse = 0.0, final_train_loss = 0.0;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using B = BaselineReadout;
    return std::tuple_cat(
        NuisanceReadout::Fields(),
        std::tuple{JsonField{"latent/ratios/wrong_action", &B::latent_wrong_action_ratio},
                   JsonField{"latent/sensitivity/wrong_action", &B::latent_wrong_action_sensitivity},
                   JsonField{"latent/sensitivity/appearance", &B::latent_appearance_sensitivity},
                   JsonField{"latent/mse_clean", &B::latent_mse_clean},
                   JsonField{"encoder_appearance_share", &B::encoder_appearance_share},
                   JsonField{"latent_spread", &B::latent_spread},
                   JsonField{"latent_spread_over_initial", &B::latent_spread_over_initial},
                   JsonField{"latent_effective_dims", &B::latent_effective_dims},
                   JsonField{"initial_latent_effective_dims", &B::initial_latent_effective_dims},
                   JsonField{"probe_train_mse", &B::probe_train_mse},
                   JsonField{"final_train_loss", &B::final_train_loss}});
  }
};
// One point of the appearance-consistency weight's curve.
struct AppearanceCurvePoint {
  double appearance_weight = 0.0;
  NuisanceRatios ratios;
  NuisanceSensitivity sensitivity;
  double next_joint_mse_clean = 0.0;
  std::optional<double> encoder_appearance_share;

  HPN_JSON_FIELDS(AppearanceCurvePoint,
                  appearance_weight, ratios, sensitivity, next_joint_mse_clean, encoder_appearance_share)
};
// One pipeline seed of the nuisance study: the joint-primary model's readouts and the rest.
struct PixelNuisanceRun : NuisanceReadout {
  double probe_mse = 0.0;
  std::optional<double> encoder_appearance_share;
  int64_t train_samples = 0, test_samples = 0, test_episodes = 0;
  double motion_threshold = 0.0, final_train_loss = 0.0;
  std::optional<std::map<std::string, BaselineReadout>> baselines;  // by ToString(PixelBaseline), when trained
  // By AppearanceCurveKey(weight), when options.appearance_weights names any.
  std::optional<std::map<std::string, AppearanceCurvePoint>> appearance_curve;

  // The curve's weights in increasing order (its keys sort as text: "10" before "3").
  std::vector<double> AppearanceWeights() const;

  static constexpr auto Fields() {
    using hpn::internal::JsonField, hpn::internal::WhenEmpty;
    using R = PixelNuisanceRun;
    return std::tuple_cat(
        NuisanceReadout::Fields(),
        std::tuple{JsonField{"probe_mse", &R::probe_mse},
                   JsonField{"encoder_appearance_share", &R::encoder_appearance_share},
                   JsonField{"train_samples", &R::train_samples}, JsonField{"test_samples", &R::test_samples},
                   JsonField{"test_episodes", &R::test_episodes}, JsonField{"motion_threshold", &R::motion_threshold},
                   JsonField{"final_train_loss", &R::final_train_loss},
                   JsonField{"baselines", &R::baselines, WhenEmpty::kOmitted},
                   JsonField{"appearance_curve", &R::appearance_curve, WhenEmpty::kOmitted}});
  }
};

// A figure per horizon, by std::to_string(H).
using ByHorizon = std::map<std::string, double>;
struct PixelMultistepRun {
  ByHorizon wrong_action_ratio, appearance_ratio, appearance_sensitivity;
  ByHorizon mse_true, mse_wrong_action, mse_appearance;
  ByHorizon oracle_wrong_action_ratio, oracle_mse_true;
  std::map<std::string, int64_t> windows;
  std::vector<int> horizons;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using R = PixelMultistepRun;
    return std::tuple{JsonField{"ratios/wrong_action", &R::wrong_action_ratio},
                      JsonField{"ratios/appearance", &R::appearance_ratio},
                      JsonField{"sensitivity/appearance", &R::appearance_sensitivity},
                      JsonField{"mse/true", &R::mse_true}, JsonField{"mse/wrong_action", &R::mse_wrong_action},
                      JsonField{"mse/appearance", &R::mse_appearance},
                      JsonField{"oracle/ratios/wrong_action", &R::oracle_wrong_action_ratio},
                      JsonField{"oracle/mse/true", &R::oracle_mse_true}, JsonField{"windows", &R::windows},
                      JsonField{"horizons", &R::horizons}};
  }
};

struct PixelAdaptationRun {
  double zero_shot = 0.0, oracle = 0.0;  // next-joint MSE
  // next-joint MSE per regime, by std::to_string(N)
  std::map<std::string, double> freeze, finetune, scratch;
  std::vector<int> shots;
  std::vector<int> held_out_operators;  // drawn per seed (the seeded report keeps them per seed only)
  int64_t test_samples = 0, pool_samples = 0, pretrain_samples = 0;

  // A regime's MSEs; throws std::out_of_range for a regime the study does not run (clone).
  const std::map<std::string, double>& Of(models::AdaptationRegime regime) const;
  std::map<std::string, double>& Of(models::AdaptationRegime regime) {
    return const_cast<std::map<std::string, double>&>(std::as_const(*this).Of(regime));
  }
  double At(models::AdaptationRegime regime, int n) const { return Of(regime).at(std::to_string(n)); }
  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using R = PixelAdaptationRun;
    return std::tuple{JsonField{"next_joint_mse/zero_shot", &R::zero_shot}, JsonField{"next_joint_mse/oracle", &R::oracle},
                      JsonField{"next_joint_mse/freeze", &R::freeze}, JsonField{"next_joint_mse/finetune", &R::finetune},
                      JsonField{"next_joint_mse/scratch", &R::scratch}, JsonField{"shots", &R::shots},
                      JsonField{"held_out_operators", &R::held_out_operators},
                      JsonField{"test_samples", &R::test_samples}, JsonField{"pool_samples", &R::pool_samples},
                      JsonField{"pretrain_samples", &R::pretrain_samples}};
  }
};

// The figures of a scoring run a pixel report keeps (the win matrix and per-generator
// breakdowns stay out: the study compares two physics factors, not generators).
// The figures a wrong operator or the pooled prior defines are null without one, as in
// hpn score's report.
struct PixelScoringFigures {
  double mass_physics_only = 0.0, mass_correct_habit = 0.0;
  std::optional<double> mass_wrong_habit, mass_pooled_habit;
  double mass_lift = 0.0;
  std::optional<double> habit_specific_lift, win_rate;
  double top1_physics_only = 0.0, top1_correct_habit = 0.0;
  std::optional<double> top1_wrong_habit, top1_pooled_habit;
  double top1_chance = 0.0, gt_feasible = 0.0, effective_chance = 0.0;
  int64_t num_trials = 0;
  int num_candidates = 0;

  static PixelScoringFigures Of(const inference::ReverseScoringResult& r);
  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using F = PixelScoringFigures;
    return std::tuple{JsonField{"mass_gt/physics_only", &F::mass_physics_only},
                      JsonField{"mass_gt/correct_habit", &F::mass_correct_habit},
                      JsonField{"mass_gt/wrong_habit", &F::mass_wrong_habit},
                      JsonField{"mass_gt/pooled_habit", &F::mass_pooled_habit}, JsonField{"mass_lift", &F::mass_lift},
                      JsonField{"habit_specific_lift", &F::habit_specific_lift}, JsonField{"win_rate", &F::win_rate},
                      JsonField{"top1/physics_only", &F::top1_physics_only},
                      JsonField{"top1/correct_habit", &F::top1_correct_habit},
                      JsonField{"top1/wrong_habit", &F::top1_wrong_habit},
                      JsonField{"top1/pooled_habit", &F::top1_pooled_habit}, JsonField{"top1/chance", &F::top1_chance},
                      JsonField{"gt_feasible", &F::gt_feasible}, JsonField{"effective_chance", &F::effective_chance},
                      JsonField{"num_trials", &F::num_trials}, JsonField{"num_candidates", &F::num_candidates}};
  }
};
struct PixelScoringRun {
  PixelScoringFigures pixel, proprio;  // l_phys through the pixel model, and from f
  double pixel_noise_sigma = 0.0, proprio_noise_sigma = 0.0;  // mean over joints

  HPN_JSON_FIELDS(PixelScoringRun, pixel, proprio, pixel_noise_sigma, proprio_noise_sigma)
};

SeededRuns<PixelNuisanceRun> RunPixelNuisanceStudy(const PixelStudyOptions& options, const StudyContext& context);
SeededRuns<PixelMultistepRun> RunPixelMultistepStudy(const PixelStudyOptions& options, const StudyContext& context);
SeededRuns<PixelAdaptationRun> RunPixelAdaptationStudy(const PixelStudyOptions& options, const StudyContext& context);
SeededRuns<PixelScoringRun> RunPixelScoringStudy(const PixelStudyOptions& options, const StudyContext& context);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PIXEL_STUDIES_H_
