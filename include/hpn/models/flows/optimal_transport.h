// hpn/models/flows/optimal_transport.h: exact minibatch optimal transport (docs/method.md §5).
//
// For x0 (d x n) and x1 (d x m) with uniform weights 1/n and 1/m, the plan
//
//   P* = argmin_P sum_ij P_ij |x0_i - x1_j|^2,   P 1 = 1/n,  P' 1 = 1/m,  P >= 0
//
// solved exactly. For n = m the optimum is a permutation (Birkhoff), found by the
// assignment solver of linear_assignment.h; otherwise, or on request, by LEMON's network
// simplex, whose contract is integer data: the masses are scaled to integers exactly
// (supplies m at sources, n at sinks) and the costs to 64-bit integers (resolution 1e-9
// of the largest cost). Every plan is checked (marginals, finiteness, sign) and a bad plan
// is an error, never a warning.
//
// SinkhornPlan is the entropic approximation for large batches (matrix scaling);
// it is not exact, and it is an error too when it does not reach its marginals.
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

enum class OtSolver { kAuto, kAssignment, kNetworkSimplex };

// The nonzero couplings of a plan: an exact plan has at most n + m - 1 of them (n for
// n = m), so they are kept sparse; a Sinkhorn plan lists every pair.
struct OtPlan {
  struct Coupling {
    int i = 0;          // column of x0
    int j = 0;          // column of x1
    double mass = 0.0;  // P_ij
  };
  int rows = 0;         // n
  int cols = 0;         // m
  std::vector<Coupling> couplings;
  double cost = 0.0;    // sum_ij P_ij |x0_i - x1_j|^2, in the data's units

  Eigen::MatrixXd Dense() const;  // n x m
};

// kAuto: the assignment solver when n = m, the network simplex otherwise. Throws
// std::invalid_argument for empty or mismatched inputs (or kAssignment with n != m),
// std::domain_error for a non-finite coordinate, std::runtime_error if the solver does
// not return an optimal, valid plan.
OtPlan ExactOtPlan(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1,
                   OtSolver solver = OtSolver::kAuto);

struct SinkhornOptions {
  double epsilon = 0.05;         // entropic regularisation, as a fraction of the mean cost
  int max_iterations = 2000;
  double tolerance = 1e-6;       // on the marginals, relative to 1/n and 1/m

  void Validate() const;
};

// The entropic plan argmin <P, C> - eps H(P) with the same marginals, by matrix-scaling
// Sinkhorn. Throws as ExactOtPlan, and std::runtime_error if the marginals are not met
// within max_iterations.
OtPlan SinkhornPlan(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1,
                    const SinkhornOptions& options = {});

// W2 = sqrt(optimal cost) between two equally weighted samples.
double Wasserstein2(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1);

// `count` index pairs (i, j) drawn i.i.d. with probability P_ij (as OT-CFM's reference
// re-pairs a minibatch).
std::vector<std::pair<int, int>> SamplePairs(const OtPlan& plan, int count, std::mt19937_64& rng);

}  // namespace hpn::models

#endif  // HPN_MODELS_OPTIMAL_TRANSPORT_H_
