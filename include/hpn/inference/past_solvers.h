// hpn/inference/past_solvers.h: the backends that solve a PastProblem (past_problem.h),
// with one Summary for all of them (docs/method.md §2, §4).
//
//   SolvePast              Ceres (Levenberg-Marquardt, bounds as box constraints):
//                          inverse dynamics (state fixed) and the MAP past. The physics
//                          term uses f's analytic Jacobian where f offers one.
//   SolvePastWithIpopt     Ipopt (L-BFGS Hessian): the most habit-likely past inside F,
//                          max lambda l_hab + l_prior  s.t. |w_phys|^2 <= chi2_{d, p}.
//   SolveInverseDynamicsBatch   many inverse-dynamics targets at once: Gauss-Newton with
//                          Levenberg-Marquardt damping per target, f and its Jacobian
//                          evaluated for all targets as one batch (GEMM-shaped); falls
//                          back to SolvePast per target for a dynamics without a Jacobian.
//
// A solve that does not converge is a result, not an error (STYLE: errors, channel 2):
// its Summary says so, and callers record it and go on. Bad input throws.
#ifndef HPN_INFERENCE_PAST_SOLVERS_H_
#define HPN_INFERENCE_PAST_SOLVERS_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/past_problem.h"

namespace hpn::inference {

enum class SolveTermination {
  kConvergence,    // the tolerances were met
  kNoConvergence,  // the iteration budget ran out; the last iterate is still usable
  kFailure,        // the solver gave up (e.g. Ipopt's restoration failed, an infeasible problem)
};
HPN_ENUM_NAMES(SolveTermination, ParseSolveTermination, "termination", {SolveTermination::kConvergence, "convergence"}, {SolveTermination::kNoConvergence, "no_convergence"}, {SolveTermination::kFailure, "failure"})

struct SolveSummary {
  SolveTermination termination = SolveTermination::kFailure;
  std::string message;          // the backend's own words, e.g. Ceres' message or Ipopt's status
  int iterations = 0;
  double initial_cost = 0.0;    // the minimised objective (1/2 sum of weighted |w|^2)
  double final_cost = 0.0;

  bool converged() const { return termination == SolveTermination::kConvergence; }
  // As ceres::Solver::Summary: the last iterate is a usable point unless the solver failed.
  bool IsSolutionUsable() const { return termination != SolveTermination::kFailure; }
  // {"termination", "converged", "message", "iterations", "initial_cost", "final_cost"}
  nlohmann::json ToJson() const;
};

struct SolvedPast {
  Eigen::VectorXd state;
  Eigen::VectorXd action;
  SolveSummary summary;
};

struct PastSolverOptions {
  int max_iterations = 50;
  double function_tolerance = 1e-10;   // relative decrease of the cost that stops a solve
  double gradient_tolerance = 1e-10;   // max-norm of the gradient that stops a solve
  double parameter_tolerance = 1e-8;   // relative step that stops a solve
  // Batched inverse dynamics: a cost 1/2 |w|^2 at or below this is solved (|w| ~ 1.4e-8
  // noise sigmas: the aim is met to working precision).
  double cost_tolerance = 1e-16;

  void Validate() const;
  nlohmann::json ToJson() const;
};

// The problem with Ceres from (initial_state, initial_action); the state start is
// ignored when the problem fixes the state. Throws std::invalid_argument for a problem
// with a feasible-set constraint (use SolvePastWithIpopt) or starts of the wrong size.
SolvedPast SolvePast(const PastProblem& problem, const Eigen::VectorXd& initial_state,
                     const Eigen::VectorXd& initial_action, const PastSolverOptions& options = {});

struct IpoptPastOptions {
  int max_iterations = 200;
  double tolerance = 1e-8;
  double constraint_tolerance = 1e-4;  // Ipopt's constr_viol_tol, absolute in |w|^2 units

  void Validate() const;
  nlohmann::json ToJson() const;
};

// The problem with Ipopt; it must have a habit term and a feasible set. The start is
// moved inside the bounds first. Throws std::invalid_argument otherwise.
SolvedPast SolvePastWithIpopt(const PastProblem& problem, const Eigen::VectorXd& initial_state,
                              const Eigen::VectorXd& initial_action, const IpoptPastOptions& options = {});

// Inverse dynamics a_i = argmin_a |S_f^{-1/2} (f(z_i, a) - z'_i)|^2 for every column i of
// states / next_states, started at initial_actions. The same answer (to the tolerances)
// as SolvePast of each target, much faster for many targets. Throws on sizes.
std::vector<SolvedPast> SolveInverseDynamicsBatch(DynamicsView dynamics, const Eigen::MatrixXd& states,
                                                  const Eigen::MatrixXd& next_states,
                                                  const Eigen::MatrixXd& initial_actions,
                                                  const PastSolverOptions& options = {});

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_PAST_SOLVERS_H_
