// hpn/inference/interventions.h: physics-facing readouts (PROTOCOL §3).
//
//   shuffle   MSE_x / MSE_true with the actions of the evaluation set permuted at fixed z,
//             MSE = mean |f(z, a) - z'|^2
#ifndef HPN_INFERENCE_INTERVENTIONS_H_
#define HPN_INFERENCE_INTERVENTIONS_H_

#include <cstdint>

#include "hpn/dataset.h"
#include "hpn/models/dynamics_model.h"

namespace hpn::inference {

struct InterventionRatio {
  double mse_true = 0.0;
  double mse_intervened = 0.0;
  double ratio = 0.0;  // mse_intervened / mse_true
};

// Throws std::invalid_argument for fewer than 2 transitions.
InterventionRatio ShuffleRatio(const models::DynamicsModel& dynamics, const TransitionTable& data,
                               uint64_t seed);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_INTERVENTIONS_H_
