// hpn/inference/predictive_spread.h: how far f's predictive distribution spreads at a
// fixed state under three kinds of action (docs/method.md §3, "predictive spread").
//
// At each of `states` evaluation states z_i (drawn without replacement, seeded), `draws`
// actions come from one of three conditions and f's predictive distribution
// N(f(z_i, a), S_f) is pooled over them:
//
//   habit_mixture   the actions other transitions of E took in the same task and phase
//                   (any operator's): what the mixture of habits does at this point of
//                   the task (their states differ a little: the nearest analogue of
//                   "other operators here" the data holds)
//   true_action     the recorded a_i plus Gaussian noise of noise_scale x the per-dim
//                   std of E's actions
//   idle            a = 0 (on stack this includes gripper command 0: closing)
//
//   spread = mean_i mean_j Var[z'_j]   (j over the first `dims` state dimensions)
//          = mean_i mean_j (Var_a f_j(z_i, a) + sigma_j^2)
//
// so idle is f's own noise alone, and the gap between the conditions is how much the
// action branches the future: action-conditioned branching, idle concentrated.
//
//   PredictiveSpread s = MeasurePredictiveSpread(f, test.Flatten(), {.dims = 7});
#ifndef HPN_INFERENCE_PREDICTIVE_SPREAD_H_
#define HPN_INFERENCE_PREDICTIVE_SPREAD_H_

#include <cstdint>
#include <tuple>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/json_fields.h"

namespace hpn::inference {

struct PredictiveSpreadOptions {
  int states = 256;           // fixed states z_i (fewer if E is smaller)
  int draws = 16;             // actions per state and condition
  double noise_scale = 0.1;   // true_action: noise std as a fraction of E's action std
  int dims = 0;               // leading state dimensions pooled; 0 = all
  uint64_t seed = 0;

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct PredictiveSpread {
  double habit_mixture = 0.0;
  double true_action = 0.0;
  double idle = 0.0;
  int64_t states = 0;
  int64_t states_without_mixture = 0;  // no other transition in their task and phase: left out of all three

  HPN_JSON_FIELDS(PredictiveSpread, habit_mixture, true_action, idle, states, states_without_mixture)
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(*this); }
};

// Throws std::invalid_argument for fewer than 2 transitions or dims beyond the state.
PredictiveSpread MeasurePredictiveSpread(DynamicsView dynamics, const TransitionTable& data,
                                         const PredictiveSpreadOptions& options);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_PREDICTIVE_SPREAD_H_
