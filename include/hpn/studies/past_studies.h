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

#include <cstdint>
#include <optional>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/operator_assignment.h"
#include "hpn/inference/past_problem.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/internal/json_fields.h"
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

// One solved past of a trial, against the recorded (z, a) of its transition.
struct SolvedPastError {
  inference::SolveSummary summary;
  double state_error = 0.0;   // |z - z*|
  double action_error = 0.0;  // |a - a*|
  double log_joint = 0.0;     // MAP: the problem's log joint at the solution
  double mahalanobis2 = 0.0;  // feasible: |w_phys|^2 at the solution
  double radius2 = 0.0;       // feasible: F's radius^2
};
struct MapPast : SolvedPastError {
  HPN_JSON_FIELDS(MapPast, summary, log_joint, state_error, action_error)
};
struct FeasiblePast : SolvedPastError {
  HPN_JSON_FIELDS(FeasiblePast, summary, mahalanobis2, radius2, state_error, action_error)
};

struct PastTrial {
  int64_t transition = 0;
  int operator_id = 0;
  std::optional<MapPast> map;            // when options.map
  std::optional<FeasiblePast> feasible;  // when options.feasible

  static constexpr auto Fields() {
    using hpn::internal::JsonField, hpn::internal::WhenEmpty;
    return std::tuple{JsonField{"transition", &PastTrial::transition}, JsonField{"operator", &PastTrial::operator_id},
                      JsonField{"map", &PastTrial::map, WhenEmpty::kOmitted},
                      JsonField{"feasible", &PastTrial::feasible, WhenEmpty::kOmitted}};
  }
};

// Shares of the trials, and the mean state error, of one kind of past.
struct PastFigures {
  double converged = 0.0;
  std::optional<double> inside_feasible_set;  // feasible pasts only
  double mean_state_error = 0.0;

  static constexpr auto Fields() {
    using hpn::internal::JsonField, hpn::internal::WhenEmpty;
    return std::tuple{JsonField{"converged", &PastFigures::converged},
                      JsonField{"inside_feasible_set", &PastFigures::inside_feasible_set, WhenEmpty::kOmitted},
                      JsonField{"mean_state_error", &PastFigures::mean_state_error}};
  }
};

struct PastStudy {
  uint64_t seed = 0;
  std::vector<PastTrial> trials;
  int64_t num_trials = 0;
  std::optional<PastFigures> map, feasible;
  nlohmann::json report;  // the stamped serialisation of the fields below

  static constexpr auto Fields() {
    using hpn::internal::JsonField, hpn::internal::WhenEmpty;
    return std::tuple{JsonField{"seed", &PastStudy::seed}, JsonField{"trials", &PastStudy::trials},
                      JsonField{"num_trials", &PastStudy::num_trials},
                      JsonField{"map", &PastStudy::map, WhenEmpty::kOmitted},
                      JsonField{"feasible", &PastStudy::feasible, WhenEmpty::kOmitted}};
  }
};

// kind "past". Progress: "past" in trials.
PastStudy RunPastStudy(inference::DynamicsView dynamics, inference::HabitsView habits, const Dataset& data,
                       const PastStudyOptions& options, const StudyContext& context = {});

struct AssignmentStudy {
  inference::Assignment assignment;
  std::vector<int> truth;             // each episode's operator
  double operator_id_chance = 0.0;    // 1 / K
  nlohmann::json report;              // the stamped serialisation

  int64_t num_episodes() const { return static_cast<int64_t>(truth.size()); }
};

// kind "assign"; known_counts constrains the episodes per operator to the data's counts.
AssignmentStudy RunAssignmentStudy(inference::HabitsView habits, const Dataset& data,
                                   inference::AssignmentOptions options, bool known_counts,
                                   const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PAST_STUDIES_H_
