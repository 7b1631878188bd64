// hpn/models/optimal_transport.h: exact minibatch optimal transport (PROTOCOL §5).
//
// For x0 (d x n) and x1 (d x m) with uniform weights 1/n and 1/m, the plan
//
//   P* = argmin_P sum_ij P_ij |x0_i - x1_j|^2,   P 1 = 1/n,  P' 1 = 1/m,  P >= 0
//
// solved exactly by LEMON's network simplex. LEMON's contract is integer data, so the
// masses are scaled to integers exactly (supplies m at sources, n at sinks) and the costs
// to 64-bit integers (resolution 1e-9 of the largest cost). The plan is checked
// (marginals to 1e-9, finiteness) and a bad plan is an error, never a warning.
//
//   hpn::models::OtPlan plan = hpn::models::ExactOtPlan(x0, x1);
//   std::vector<std::pair<int, int>> pairs = hpn::models::SamplePairs(plan, 256, rng);
#ifndef HPN_MODELS_OPTIMAL_TRANSPORT_H_
#define HPN_MODELS_OPTIMAL_TRANSPORT_H_

#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace hpn::models {

struct OtPlan {
  Eigen::MatrixXd plan;   // n x m, entries sum to 1
  double cost = 0.0;      // sum_ij P_ij |x0_i - x1_j|^2, in the data's units
};

// Throws std::invalid_argument for empty or mismatched inputs, std::domain_error for a
// non-finite coordinate, std::runtime_error if the solver does not return an optimal,
// valid plan.
OtPlan ExactOtPlan(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1);

// W2 = sqrt(optimal cost) between two equally weighted samples.
double Wasserstein2(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1);

// `count` index pairs (i, j) drawn i.i.d. with probability P_ij (as OT-CFM's reference
// re-pairs a minibatch).
std::vector<std::pair<int, int>> SamplePairs(const OtPlan& plan, int count, std::mt19937_64& rng);

}  // namespace hpn::models

#endif  // HPN_MODELS_OPTIMAL_TRANSPORT_H_
