// hpn/inference/past_solvers.h: candidate pasts found by optimisation with Ceres
// (PROTOCOL §2, §4).
//
//   inverse dynamics   a* = argmin_a |(f(z, a) - z') / sigma_f|^2          z fixed
//   MAP past           (z, a)* = argmax l_phys + lambda l_hab(k) + l_prior(z)
//                      l_prior(z) = log N(z; z_ref, diag(sigma_prior^2))
//
// Both use the factors of factors.h through Ceres autodiff, so they optimise exactly
// the log joint the scorer normalises. A solve that does not converge is a result (its
// summary says so), not an error: callers record it and go on with other candidates.
#ifndef HPN_INFERENCE_PAST_SOLVERS_H_
#define HPN_INFERENCE_PAST_SOLVERS_H_

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/models/dynamics_model.h"
#include "hpn/models/habit_model.h"

namespace hpn::inference {

struct SolveSummary {
  bool converged = false;
  double initial_cost = 0.0;   // Ceres' cost: |r|^2 / 2 summed over factors
  double final_cost = 0.0;
  int iterations = 0;
  std::string message;         // Ceres' termination message

  nlohmann::json ToJson() const;
};

struct PastSolverOptions {
  int max_iterations = 50;
  double function_tolerance = 1e-10;
  double lambda = 1.0;             // habit weight in the MAP past
  double prior_sigma = 0.1;        // state prior scale (state units)
};

struct SolvedPast {
  Eigen::VectorXd state;
  Eigen::VectorXd action;
  SolveSummary summary;
};

// Starts from `initial_action` (e.g. (z' - z) / dt). Throws std::invalid_argument on
// sizes that disagree with f, std::domain_error on non-finite input.
SolvedPast SolveInverseDynamics(const models::DynamicsModel& dynamics, const Eigen::VectorXd& state,
                                const Eigen::VectorXd& next_state,
                                const Eigen::VectorXd& initial_action,
                                const PastSolverOptions& options = {});

// The MAP past under physics, operator k's habit (command u) and the state prior around
// reference_state, started at (initial_state, initial_action). operator_id may be
// HabitModel::kAnyOperator for a pooled model; habit may be null (physics and prior only).
SolvedPast SolveMapPast(const models::DynamicsModel& dynamics, const models::HabitModel* habit,
                        int operator_id, const Eigen::VectorXd& next_state,
                        const Eigen::VectorXd& command, const Eigen::VectorXd& reference_state,
                        const Eigen::VectorXd& initial_state, const Eigen::VectorXd& initial_action,
                        const PastSolverOptions& options = {});

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_PAST_SOLVERS_H_
