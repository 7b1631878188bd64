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
//   nlohmann::json report = hpn::studies::RunPixelNuisanceStudy(PixelStudyOptions{}, context);
#ifndef HPN_STUDIES_PIXEL_STUDIES_H_
#define HPN_STUDIES_PIXEL_STUDIES_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/model_training.h"
#include "hpn/models/pixels/pixel_baselines.h"
#include "hpn/models/pixels/pixel_model.h"
#include "hpn/models/pixels/rendered_observations.h"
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

nlohmann::json RunPixelNuisanceStudy(const PixelStudyOptions& options, const StudyContext& context);
nlohmann::json RunPixelMultistepStudy(const PixelStudyOptions& options, const StudyContext& context);
nlohmann::json RunPixelAdaptationStudy(const PixelStudyOptions& options, const StudyContext& context);
nlohmann::json RunPixelScoringStudy(const PixelStudyOptions& options, const StudyContext& context);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PIXEL_STUDIES_H_
