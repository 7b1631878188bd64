// hpn/studies/flow_adaptation.h: flow experiment (c) of docs/method.md §5.
//
// A physics flow p(z' | z, a) trained without operator K meets K's N shots (z, u, a, z')
// in one of two regimes:
//   freeze   the flow's velocity field is held fixed; only a thin g: [z; u] -> a is fitted,
//            by the CFM loss through the frozen field plus w |g(z, u) - a|^2 on the recorded
//            actions (w = AdaptationOptions::action_weight, as Adapt);
//   scratch  a new entangled flow p(z' | z, u) is trained on the N shots alone.
// Both are scored on K's held-out transitions: the exact log-density log p(z' | z, u)
// (CVODE) and the error of the next state the flow maps the source's mean to.
//
//   FlowAdaptationResult r = AdaptFlow(physics_flow, shots, heldout, options);
#ifndef HPN_STUDIES_FLOW_ADAPTATION_H_
#define HPN_STUDIES_FLOW_ADAPTATION_H_

#include <optional>
#include <tuple>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/flows/flow_sampling.h"
#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/models/flows/physics_flow.h"
#include "hpn/internal/json_fields.h"

namespace hpn::studies {

struct FlowAdaptationOptions {
  models::AdaptationRegime regime = models::AdaptationRegime::kFreeze;  // freeze or scratch
  models::AdaptationOptions interface;        // g's widths, activation, action weight
  int interface_iterations = 1500;            // Adam steps on g (freeze)
  // Width of the probability path g is fitted through: the one the frozen flow was trained
  // with (a FlowModel does not record it).
  double path_sigma = models::PhysicsFlowOptions::DefaultTraining().sigma;
  models::PhysicsFlowOptions scratch = ScratchDefaults();  // the scratch flow (scratch)
  int batch_size = 256;                       // draws per step, shots sampled with replacement
  double learning_rate = 3e-3;                // of g
  uint64_t seed = 0;
  models::FlowDensityOptions density{{ode::OdeMethod::kAdams, 1e-4, 1e-4}};
  int max_heldout = 400;                      // held-out transitions scored (the first ones)

  // Entangled conditioning (z, u), 64-64 field, 3000 iterations.
  static models::PhysicsFlowOptions ScratchDefaults();
  void Validate() const;
  nlohmann::json ToJson() const;
};

struct FlowAdaptationResult {
  double heldout_log_density = 0.0;  // mean over the held-out transitions
  double next_state_mse = 0.0;       // mean |z'_hat - z'|^2
  ode::OdeSummary density_solve;

  HPN_JSON_FIELDS(FlowAdaptationResult, heldout_log_density, next_state_mse, density_solve)
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(*this); }
};

// physics: a physics flow (condition [z; a]); shots and heldout of one operator.
// Throws std::invalid_argument for empty sets, dimensions that disagree, or a finetune
// regime (not part of this experiment).
FlowAdaptationResult AdaptFlow(const models::FlowModel& physics, const TransitionTable& shots,
                               const TransitionTable& heldout, const FlowAdaptationOptions& options);

// The reference point: the frozen physics flow scored with the held-out transitions' own
// (true) actions.
FlowAdaptationResult ScoreWithTrueActions(const models::FlowModel& physics, const TransitionTable& heldout,
                                          const FlowAdaptationOptions& options);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_FLOW_ADAPTATION_H_
