// hpn/studies/pixel_studies.h: the nuisance readouts of docs/method.md §7 on rendered
// arm7 frames, with the whole pipeline repeated per seed (world draw, rendering, split,
// every model's training, the interventions' draws).
//
// Per seed: an arm7 corpus rendered from cam0 and cam1; a quarter of its episodes held
// out (each (operator, task) pair keeping one in training); the joint-primary pixel model
// trained on cam0's frames of the rest; then on the held-out transitions that pass the
// model's motion filter, the next-joint MSE (`next_joint_mse.*`)
//
//   clean                     cam0 frames, true actions
//   wrong_action              the actions shuffled among the evaluated transitions
//   appearance                the same states rendered again under freshly drawn c (do(c))
//   second_camera             cam1's frames (never trained on)
//   appearance_second_camera  cam1 under do(c)
//
// `ratios.*` are each over clean, but appearance_second_camera over second_camera (cam1
// under do(c) against cam1 as recorded), beside a proprioceptive oracle: hpn's
// joint-space f trained on the same episodes, on the same transitions. Because the
// held-out frames' own c is as new to the model as a redrawn one, ratios.appearance is
// ~1 for any model; `sensitivity.*` is the evidence: how far the prediction itself moves
// under do(c) (or shuffled actions), paired per transition, over the clean error.
//
//   nlohmann::json report = hpn::studies::RunPixelNuisanceStudy(PixelStudyOptions{}, context);
#ifndef HPN_STUDIES_PIXEL_STUDIES_H_
#define HPN_STUDIES_PIXEL_STUDIES_H_

#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/models/arm7_world.h"
#include "hpn/models/pixel_model.h"
#include "hpn/models/rendered_observations.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

struct PixelStudyOptions {
  models::Arm7Options world;         // default: 8 operators x 4 tasks x 2 episodes x 120 steps
  models::RenderConfig rendering;    // default: cam0, cam1, 64 x 64, c redrawn every frame
  models::PixelTraining training;
  double test_fraction = 0.25;       // of the episodes, held out
  std::vector<uint64_t> seeds = {0, 1, 2};
  std::filesystem::path work_dir;    // the rendered corpora (pixels_seed<S>.h5) go here; empty: a temp folder

  PixelStudyOptions();
  // 32 x 32, 16 episodes of 60 steps, a narrower network, fewer epochs: the tests' size.
  static PixelStudyOptions Quick();
  void Validate() const;
  nlohmann::json ToJson() const;
};

nlohmann::json RunPixelNuisanceStudy(const PixelStudyOptions& options, const StudyContext& context);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PIXEL_STUDIES_H_
