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

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/studies/flow_adaptation.h"
#include "hpn/studies/flow_toy_experiment.h"
#include "hpn/models/flows/physics_flow.h"
#include "hpn/internal/json_fields.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

// report is kind "flow_toy".
struct FlowToyStudy : SeededRuns<FlowToyFigures> {
  std::optional<FlowToyResult> first;  // the first seed's samples and trajectory (none on a rank without seeds)
};
// Progress: "flow toy" in iterations of each seed.
FlowToyStudy FlowToyOverSeeds(studies::FlowToyOptions options, const std::vector<uint64_t>& seeds,
                              const StudyContext& context = {});

// One seed's physics flow: its CFM loss on held-out episodes with their own and with
// shuffled actions.
struct FlowPhysicsRun {
  double loss_true = 0.0;
  double loss_shuffled = 0.0;
  double cfm_shuffle = 0.0;  // loss_shuffled / loss_true

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"cfm_loss/true", &FlowPhysicsRun::loss_true},
                      JsonField{"cfm_loss/shuffled", &FlowPhysicsRun::loss_shuffled},
                      JsonField{"ratios/cfm_shuffle", &FlowPhysicsRun::cfm_shuffle}};
  }
};

// kind "flow_physics". Progress: "train physics flow" in iterations of each seed.
SeededRuns<FlowPhysicsRun> FlowPhysicsOverSeeds(const Dataset& data, models::PhysicsFlowOptions options, double test_fraction,
                                                const std::vector<uint64_t>& seeds,
                                                const StudyContext& context = {});

// One seed's frozen physics flow against the scratch flow: the reference scored with the
// held-out transitions' true actions, and each budget's regimes.
struct FlowAdaptationRun {
  FlowAdaptationResult true_actions;
  // shots[std::to_string(N)][ToString(regime)], regimes freeze and scratch
  std::map<std::string, std::map<std::string, FlowAdaptationResult>> shots;

  const FlowAdaptationResult& At(int budget, models::AdaptationRegime regime) const;
  HPN_JSON_FIELDS(FlowAdaptationRun, true_actions, shots)
};

// kind "flow_adapt". Progress: "train physics flow", then "adapt" per budget and regime.
SeededRuns<FlowAdaptationRun> FlowAdaptationOverSeeds(const Dataset& data, int operator_id, const std::vector<int>& budgets,
                                                      models::PhysicsFlowOptions physics,
                                                      FlowAdaptationOptions adaptation,
                                                      const std::vector<uint64_t>& seeds,
                                                      const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_FLOW_STUDIES_H_
