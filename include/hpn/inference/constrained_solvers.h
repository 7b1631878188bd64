// hpn/inference/constrained_solvers.h: the constrained problems of PROTOCOL §4, solved
// with Ipopt.
//
// (a) The most habit-likely past inside the physics-feasible set
//
//       max_{z, a}  l_hab(z, a; k) + l_prior(z)
//       s.t.        |(f(z, a) - z') / sigma_f|^2 <= chi2_{d, 0.99}       (z, a) in bounds
//
//     with the state prior N(z; z_ref, prior_sigma^2) and the joint and action limits as
//     bounds. Gradients come from the factors' Jets; the Hessian is Ipopt's L-BFGS.
//
// (b) Operator assignment: soft weights W (episodes x K) on the simplex,
//
//       max_W  sum_ik W_ik L_ik + tau * sum_ik -W_ik log W_ik
//       s.t.   sum_k W_ik = 1 for every episode,   sum_i W_ik = n_k if counts are known
//
//     with L_ik = sum_t l_hab(t; k) over episode i. The hard assignment is argmax_k W_ik;
//     its accuracy is taken after the best one-to-one matching of labels (min-cost flow).
//
// An infeasible or unconverged solve is a result: `status` and `converged` say so.
#ifndef HPN_INFERENCE_CONSTRAINED_SOLVERS_H_
#define HPN_INFERENCE_CONSTRAINED_SOLVERS_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/dynamics_model.h"
#include "hpn/models/habit_model.h"

namespace hpn::inference {

struct IpoptSummary {
  bool converged = false;
  std::string status;     // Ipopt's ApplicationReturnStatus, e.g. "Solve_Succeeded"
  int iterations = 0;
  double objective = 0.0;

  nlohmann::json ToJson() const;
};

struct FeasiblePastOptions {
  double chi2_probability = 0.99;   // F's radius: the chi-square quantile of d_z
  double prior_sigma = 0.1;         // state prior scale around reference_state
  Eigen::VectorXd state_lower, state_upper;    // empty = unbounded
  Eigen::VectorXd action_lower, action_upper;  // empty = unbounded
  int max_iterations = 200;
  double tolerance = 1e-8;
};

struct FeasiblePast {
  Eigen::VectorXd state;
  Eigen::VectorXd action;
  double mahalanobis2 = 0.0;   // |(f(z, a) - z') / sigma_f|^2 at the solution
  double radius2 = 0.0;        // chi2_{d, p}
  IpoptSummary summary;
};

// Throws std::invalid_argument / std::domain_error on bad sizes, bounds or values.
FeasiblePast SolveFeasiblePast(const models::DynamicsModel& dynamics, const models::HabitModel& habit,
                               int operator_id, const Eigen::VectorXd& next_state,
                               const Eigen::VectorXd& command, const Eigen::VectorXd& reference_state,
                               const Eigen::VectorXd& initial_state,
                               const Eigen::VectorXd& initial_action,
                               const FeasiblePastOptions& options = {});

struct AssignmentOptions {
  double tau = 1.0;                  // entropy weight, > 0
  std::vector<double> known_counts;  // empty, or episodes per operator (sums to E)
  int max_iterations = 500;
  double tolerance = 1e-9;
};

struct Assignment {
  Eigen::MatrixXd weights;           // E x K soft weights
  std::vector<int> hard;             // argmax_k per episode
  std::vector<int> matched;          // hard labels after the best matching to the truth
  double accuracy = 0.0;             // of `matched` against the truth (if given)
  IpoptSummary summary;

  nlohmann::json ToJson() const;
};

// log_likelihood: E x K. truth (may be empty): true operator per episode, for accuracy.
Assignment AssignOperators(const Eigen::MatrixXd& log_likelihood, const std::vector<int>& truth,
                           const AssignmentOptions& options = {});

// L_ik = sum_t l_hab(t; k) for every episode of `data`.
Eigen::MatrixXd EpisodeLogLikelihoods(const models::HabitModel& habits, const Dataset& data);

// Best one-to-one relabelling of `labels` onto `truth` (K labels each): returns mapping
// m with m[label] = truth label, maximising agreements (LEMON network simplex).
std::vector<int> BestLabelMatching(const std::vector<int>& labels, const std::vector<int>& truth,
                                   int num_labels);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_CONSTRAINED_SOLVERS_H_
