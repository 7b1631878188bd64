// hpn/studies/pixel_physics.h: the physics factor read through a pixel model
// (docs/method.md §7), for ReverseScoringOptions::physics:
//
//   l_phys(z, a; z') = log N(j'; j_hat'(r(z, c), a), diag sigma^2)
//
// Each candidate state z is drawn by the renderer under a nuisance c from `ranges`,
// with a seed derived from the bytes of z and the options' seed, so a candidate gets
// the same frame whatever order or thread it is scored in; j_hat' is the pixel model's
// next-joint prediction from that frame; sigma is the model's residual scale on its
// moving training transitions (FitPixelNoise: training residuals, so on the optimistic
// side, where f's sigma comes from held-out ones). The candidate's state enters only
// through its rendered frame: the pixel model never sees z itself.
//
//   DiagonalGaussian noise = FitPixelNoise(model, train);
//   options.physics = MakePixelPhysicsLikelihood(model, *renderer, noise, {});
#ifndef HPN_STUDIES_PIXEL_PHYSICS_H_
#define HPN_STUDIES_PIXEL_PHYSICS_H_

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/inference/candidate_scorer.h"
#include "hpn/models/pixels/nuisance.h"
#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/pixel_model.h"

namespace hpn::studies {

struct PixelPhysicsOptions {
  std::string camera = "cam0";  // the camera the model was trained on
  models::NuisanceRanges ranges;  // c of each candidate's frame
  uint64_t seed = 0;

  nlohmann::json ToJson() const;
};

// Per joint, the root mean square of j_hat' - j' over `train`'s transitions that pass
// the model's motion filter. Throws std::invalid_argument when none passes.
densities::DiagonalGaussian FitPixelNoise(const models::PixelModel& model, const models::PixelSamples& train);

// l_phys through `model` with frames from `renderer` (both must outlive the function;
// calls are serialised on one renderer, which draws on whatever thread calls it).
// Throws std::invalid_argument for a camera the renderer lacks or a noise model of the
// wrong size. The function renders each whole state z and scores the model's prediction
// of the first J rows of z' (J: the model's joints); it throws std::invalid_argument for
// states of fewer than J rows or next states of another size.
inference::PhysicsLogLikelihood MakePixelPhysicsLikelihood(const models::PixelModel& model, models::ObservationModel& renderer,
                                                const densities::DiagonalGaussian& noise, const PixelPhysicsOptions& options);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PIXEL_PHYSICS_H_
