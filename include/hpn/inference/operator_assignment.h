// hpn/inference/operator_assignment.h: which operator recorded each episode (docs/method.md §4),
// as soft weights fitted with Ipopt.
//
//   max_W  sum_ik W_ik L_ik + tau sum_ik -W_ik log W_ik
//   s.t.   sum_k W_ik = 1 for every episode,   sum_i W_ik = n_k if the counts are known
//
// with L_ik = sum_t l_hab(t; k) over episode i (EpisodeLogLikelihoods, reverse_scorer.h).
// The hard assignment is argmax_k W_ik; its accuracy is taken after the best one-to-one
// matching of labels (hpn's linear assignment solver). An unconverged solve is a result:
// the summary says so.
//
//   Assignment a = AssignOperators(EpisodeLogLikelihoods(habits, data), truth, {});
#ifndef HPN_INFERENCE_OPERATOR_ASSIGNMENT_H_
#define HPN_INFERENCE_OPERATOR_ASSIGNMENT_H_

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/inference/past_solvers.h"

namespace hpn::inference {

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
  SolveSummary summary;

  nlohmann::json ToJson() const;
};

// log_likelihood: E x K. truth (may be empty): true operator per episode, for accuracy.
// Throws std::invalid_argument / std::domain_error for bad sizes, counts or values.
Assignment AssignOperators(const Eigen::MatrixXd& log_likelihood, const std::vector<int>& truth,
                           const AssignmentOptions& options = {});

// The relabelling m of `labels` onto `truth` (K labels each, m[label] = true label) with
// the most agreements: a linear assignment on the agreement counts.
std::vector<int> BestLabelMatching(const std::vector<int>& labels, const std::vector<int>& truth, int num_labels);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_OPERATOR_ASSIGNMENT_H_
