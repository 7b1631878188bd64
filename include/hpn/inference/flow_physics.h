// hpn/inference/flow_physics.h: a physics flow (models/flows/physics_flow.h) as the reverse
// scorer's physics factor (docs/method.md §5).
//
//   l_phys = log p(z' | z, a),   y = z' - z,   c = [z; a]
//
//   options.physics = hpn::inference::MakeFlowPhysicsLikelihood(flow, density_options);
#ifndef HPN_INFERENCE_FLOW_PHYSICS_H_
#define HPN_INFERENCE_FLOW_PHYSICS_H_

#include "hpn/inference/candidate_scorer.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/models/flows/flow_sampling.h"

namespace hpn::inference {

// For ReverseScoringOptions::physics (`hpn score --physics flow`); `flow` must outlive the
// returned function, which is thread-safe (one workspace per call). A solve that fails is
// an error (std::runtime_error), since a missing likelihood cannot be ranked.
PhysicsLogLikelihood MakeFlowPhysicsLikelihood(const models::FlowModel& flow,
                                               const models::FlowDensityOptions& options);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_FLOW_PHYSICS_H_
