#include "hpn/models/flows/optimal_transport.h"

#include <lemon/network_simplex.h>
#include <lemon/static_graph.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/models/flows/linear_assignment.h"
#include "hpn/rng.h"

namespace hpn::models {

Eigen::MatrixXd OtPlan::Dense() const {
  Eigen::MatrixXd plan = Eigen::MatrixXd::Zero(rows, cols);
  for (const Coupling& c : couplings) plan(c.i, c.j) += c.mass;
  return plan;
}

namespace {

constexpr const char* kExact = "ExactOtPlan";

void CheckSamples(const char* function, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) {
  if (x0.cols() == 0 || x1.cols() == 0) hpn::internal::ThrowInvalidArgument(function, "a sample is empty.");
  hpn::internal::CheckSizeMatch(function, "x1.rows()", x1.rows(), "x0.rows()", x0.rows());
  hpn::internal::CheckAllFinite(function, "x0", x0);
  hpn::internal::CheckAllFinite(function, "x1", x1);
}

// Squared distances |x0_i|^2 + |x1_j|^2 - 2 x0_i . x1_j, clamped at 0 against rounding,
// into a buffer reused per thread: fresh memory costs a page fault per 4 KiB, ~20 ms for
// the 8 MB of a 1024 x 1024 cost, as much as the solve.
const RowMajorMatrixXd& SquaredDistances(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) {
  thread_local RowMajorMatrixXd cost;
  const int64_t n = x0.cols(), m = x1.cols();
  cost.resize(n, m);
  cost.noalias() = -2.0 * x0.transpose() * x1;
  cost.colwise() += x0.colwise().squaredNorm().transpose();
  cost.rowwise() += x1.colwise().squaredNorm();
  cost = cost.cwiseMax(0.0);
  return cost;
}

// Fills in the cost and refuses a plan that misses its marginals: that is a bug somewhere
// below, or a Sinkhorn run that did not converge.
void Finish(const char* function, const RowMajorMatrixXd& cost, double tolerance, OtPlan* plan) {
  Eigen::ArrayXd row_mass = Eigen::ArrayXd::Zero(plan->rows), col_mass = Eigen::ArrayXd::Zero(plan->cols);
  plan->cost = 0.0;
  for (const OtPlan::Coupling& c : plan->couplings) {
    if (!std::isfinite(c.mass) || c.mass < 0.0) {
      throw std::runtime_error(std::string(function) + ": the plan has a negative or non-finite entry.");
    }
    row_mass[c.i] += c.mass;
    col_mass[c.j] += c.mass;
    plan->cost += c.mass * cost(c.i, c.j);
  }
  const double row_error = (row_mass * plan->rows - 1.0).abs().maxCoeff();
  const double col_error = (col_mass * plan->cols - 1.0).abs().maxCoeff();
  if (row_error > tolerance || col_error > tolerance) {
    throw std::runtime_error(std::string(function) + ": the plan misses its marginals (relative error " +
                             hpn::internal::FormatValue(std::max(row_error, col_error)) + ").");
  }
}

void AssignmentPlan(const RowMajorMatrixXd& cost, OtPlan* plan) {
  const std::vector<int> column = SolveLinearAssignment(cost);
  for (int i = 0; i < plan->rows; ++i) plan->couplings.push_back({i, column[i], 1.0 / plan->rows});
}

void NetworkSimplexPlan(const RowMajorMatrixXd& cost, OtPlan* plan) {
  const int n = plan->rows, m = plan->cols;
  const double max_cost = cost.maxCoeff();
  const double scale = max_cost > 0.0 ? 1e9 / max_cost : 1.0;  // int64 total cost stays far from overflow

  // Complete bipartite graph, arcs in (source, target) order as StaticDigraph requires.
  std::vector<std::pair<int, int>> arcs;
  arcs.reserve(static_cast<size_t>(n) * m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) arcs.emplace_back(i, n + j);
  }
  lemon::StaticDigraph graph;
  graph.build(n + m, arcs.begin(), arcs.end());
  using Simplex = lemon::NetworkSimplex<lemon::StaticDigraph, int64_t, int64_t>;
  lemon::StaticDigraph::ArcMap<int64_t> arc_cost(graph);
  const auto arc = [&](int i, int j) { return graph.arc(static_cast<int>(static_cast<int64_t>(i) * m + j)); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) arc_cost[arc(i, j)] = static_cast<int64_t>(std::llround(cost(i, j) * scale));
  }
  // Masses 1/n and 1/m times lcm(n, m): integers lcm/n and lcm/m (1 and 1 when n = m).
  const int64_t common = std::lcm(static_cast<int64_t>(n), static_cast<int64_t>(m));
  lemon::StaticDigraph::NodeMap<int64_t> supply(graph);
  for (int i = 0; i < n; ++i) supply[graph.node(i)] = common / n;
  for (int j = 0; j < m; ++j) supply[graph.node(n + j)] = -(common / m);
  Simplex simplex(graph);
  simplex.costMap(arc_cost).supplyMap(supply);
  if (simplex.run() != Simplex::OPTIMAL) {
    throw std::runtime_error("ExactOtPlan: the network simplex found no optimal plan.");
  }
  const double total = static_cast<double>(common);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const int64_t flow = simplex.flow(arc(i, j));
      if (flow != 0) plan->couplings.push_back({i, j, flow / total});
    }
  }
}

}  // namespace

OtPlan ExactOtPlan(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1, OtSolver solver) {
  CheckSamples(kExact, x0, x1);
  const bool square = x0.cols() == x1.cols();
  if (solver == OtSolver::kAssignment && !square) {
    hpn::internal::ThrowInvalidArgument(kExact, "the assignment solver needs samples of equal size.");
  }
  const RowMajorMatrixXd& cost = SquaredDistances(x0, x1);
  OtPlan plan;
  plan.rows = static_cast<int>(x0.cols());
  plan.cols = static_cast<int>(x1.cols());
  if (solver == OtSolver::kAssignment || (solver == OtSolver::kAuto && square)) {
    AssignmentPlan(cost, &plan);
  } else {
    NetworkSimplexPlan(cost, &plan);
  }
  Finish(kExact, cost, 1e-9, &plan);
  return plan;
}

void SinkhornOptions::Validate() const {
  hpn::internal::CheckPositive("SinkhornOptions", "epsilon", epsilon);
  hpn::internal::CheckPositive("SinkhornOptions", "max_iterations", max_iterations);
  hpn::internal::CheckPositive("SinkhornOptions", "tolerance", tolerance);
}

OtPlan SinkhornPlan(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1, const SinkhornOptions& options) {
  constexpr const char* kFunction = "SinkhornPlan";
  options.Validate();
  CheckSamples(kFunction, x0, x1);
  const int n = static_cast<int>(x0.cols()), m = static_cast<int>(x1.cols());
  const RowMajorMatrixXd& cost = SquaredDistances(x0, x1);
  const double mean_cost = cost.mean();
  const double epsilon = options.epsilon * (mean_cost > 0.0 ? mean_cost : 1.0);
  // Scaling form: P = diag(r) K diag(c) with K = exp(-C / eps), r and c alternately
  // matched to the row and column marginals; two matrix-vector products per iteration.
  // exp(-C / eps) underflows past C / eps ~ 700: refuse rather than divide by zero.
  if (cost.maxCoeff() / epsilon > 700.0) {
    hpn::internal::ThrowInvalidArgument(
        kFunction, "epsilon " + hpn::internal::FormatValue(options.epsilon) +
                       " of the mean cost is too small for this sample (the kernel underflows); raise it "
                       "or use ExactOtPlan.");
  }
  const RowMajorMatrixXd kernel = (-cost.array() / epsilon).exp().matrix();
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(n, 1.0 / n), b = Eigen::VectorXd::Constant(m, 1.0 / m);
  Eigen::VectorXd r = Eigen::VectorXd::Ones(n), c = Eigen::VectorXd::Ones(m);
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    c = b.cwiseQuotient(kernel.transpose() * r);
    const Eigen::VectorXd row_mass = r.cwiseProduct(kernel * c);
    // Columns are exact after the c update; the rows tell whether it has converged.
    if ((row_mass - a).cwiseAbs().maxCoeff() * n <= options.tolerance) break;
    r = a.cwiseQuotient(kernel * c);
  }
  OtPlan plan;
  plan.rows = n;
  plan.cols = m;
  plan.couplings.reserve(static_cast<size_t>(n) * m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) plan.couplings.push_back({i, j, r[i] * kernel(i, j) * c[j]});
  }
  Finish(kFunction, cost, options.tolerance, &plan);
  return plan;
}

double Wasserstein2(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) {
  return std::sqrt(ExactOtPlan(x0, x1).cost);
}

std::vector<std::pair<int, int>> SamplePairs(const OtPlan& plan, int count, std::mt19937_64& rng) {
  hpn::internal::CheckPositive("SamplePairs", "count", count);
  if (plan.couplings.empty()) hpn::internal::ThrowInvalidArgument("SamplePairs", "the plan is empty.");
  // Cumulative mass over the couplings; a uniform draw picks one by bisection.
  std::vector<double> cumulative(plan.couplings.size());
  double sum = 0.0;
  for (size_t k = 0; k < plan.couplings.size(); ++k) cumulative[k] = sum += plan.couplings[k].mass;
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(count);
  for (int c = 0; c < count; ++c) {
    const double u = Uniform01(rng) * sum;
    const size_t k = std::min<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
                                      plan.couplings.size() - 1);
    pairs.emplace_back(plan.couplings[k].i, plan.couplings[k].j);
  }
  return pairs;
}

}  // namespace hpn::models
