// hpn/studies/flow_studies.h: the flow experiments of docs/method.md §5 as studies over seeds.
//
//   FlowToyOverSeeds          (a) OT-CFM / I-CFM on the 2-D toys: W2, NFE    (`hpn flow toy`)
//   FlowPhysicsOverSeeds      (b) the physics flow's CFM loss, shuffled / true actions
//                             (`hpn flow physics`); each seed splits the episodes, trains
//                             and shuffles anew
//   FlowAdaptationOverSeeds   (c) a frozen physics flow + thin g against a scratch flow on
//                             (z, u), held-out operator, over shot budgets (`hpn flow adapt`)
#ifndef HPN_STUDIES_FLOW_STUDIES_H_
#define HPN_STUDIES_FLOW_STUDIES_H_

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/studies/flow_adaptation.h"
#include "hpn/studies/flow_toy_experiment.h"
#include "hpn/models/flows/physics_flow.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

struct FlowToyStudy {
  nlohmann::json report;                           // kind "flow_toy"
  std::optional<studies::FlowToyResult> first;  // the first seed's samples and trajectory
};
// Progress: "flow toy" in iterations of each seed.
FlowToyStudy FlowToyOverSeeds(studies::FlowToyOptions options, const std::vector<uint64_t>& seeds,
                              const StudyContext& context = {});

// kind "flow_physics". Progress: "train physics flow" in iterations of each seed.
nlohmann::json FlowPhysicsOverSeeds(const Dataset& data, models::PhysicsFlowOptions options, double test_fraction,
                                    const std::vector<uint64_t>& seeds, const StudyContext& context = {});

// kind "flow_adapt". Progress: "train physics flow", then "adapt" per budget and regime.
nlohmann::json FlowAdaptationOverSeeds(const Dataset& data, int operator_id, const std::vector<int>& budgets,
                                       models::PhysicsFlowOptions physics, studies::FlowAdaptationOptions adaptation,
                                       const std::vector<uint64_t>& seeds, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_FLOW_STUDIES_H_
