// hpn/studies/past_studies.h: the optimisers of docs/method.md §4 run over a dataset.
//
//   RunPastStudy        for N target transitions (seeded), the MAP past (Ceres: physics +
//                       the true operator's habit + a state prior around z') and/or the
//                       most habit-likely past inside F (Ipopt, the world's joint and
//                       action limits as bounds); per trial the summary and the distance
//                       to the truth                                          (`hpn past`)
//   RunAssignmentStudy  soft operator weights per episode on the simplex (Ipopt), the
//                       hard assignment and its accuracy after label matching (`hpn assign`)
#ifndef HPN_STUDIES_PAST_STUDIES_H_
#define HPN_STUDIES_PAST_STUDIES_H_

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/operator_assignment.h"
#include "hpn/inference/past_problem.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

struct PastStudyOptions {
  int trials = 20;
  bool map = true;
  bool feasible = false;
  double prior_sigma = 0.1;             // the state prior's scale around z' (state units)
  // A learned state prior p(z) in place of the Gaussian around z' (it must outlive the call).
  const densities::StateDensity* state_prior = nullptr;
  double feasible_probability = 0.99;   // F's coverage
  inference::PastSolverOptions ceres;
  inference::IpoptPastOptions ipopt;
  uint64_t seed = 0;

  void Validate() const;
  nlohmann::json ToJson() const;
};

// The joint limits and twice the velocity limits of a world that records them in its
// metadata (arm7: physics.lower, physics.upper, physics.velocity_limit); empty otherwise.
inference::PastBounds WorldPastBounds(const Dataset& data);

// kind "past". Progress: "past" in trials.
nlohmann::json RunPastStudy(inference::DynamicsView dynamics, inference::HabitsView habits, const Dataset& data,
                            const PastStudyOptions& options, const StudyContext& context = {});

// kind "assign"; known_counts constrains the episodes per operator to the data's counts.
nlohmann::json RunAssignmentStudy(inference::HabitsView habits, const Dataset& data,
                                  inference::AssignmentOptions options, bool known_counts,
                                  const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PAST_STUDIES_H_
