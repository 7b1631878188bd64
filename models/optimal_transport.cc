#include "hpn/models/optimal_transport.h"

#include <lemon/network_simplex.h>
#include <lemon/static_graph.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

OtPlan ExactOtPlan(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) {
  constexpr const char* kFunction = "ExactOtPlan";
  const int n = static_cast<int>(x0.cols()), m = static_cast<int>(x1.cols());
  if (n == 0 || m == 0) hpn::internal::ThrowInvalidArgument(kFunction, "a sample is empty.");
  hpn::internal::CheckSizeMatch(kFunction, "x1.rows()", x1.rows(), "x0.rows()", x0.rows());
  hpn::internal::CheckAllFinite(kFunction, "x0", x0);
  hpn::internal::CheckAllFinite(kFunction, "x1", x1);

  // Squared distances |x0_i|^2 + |x1_j|^2 - 2 x0_i . x1_j, clamped at 0 against rounding.
  const Eigen::MatrixXd cost = ((x0.colwise().squaredNorm().transpose().replicate(1, m) +
                                 x1.colwise().squaredNorm().replicate(n, 1)) -
                                2.0 * x0.transpose() * x1)
                                   .cwiseMax(0.0);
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
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      arc_cost[graph.arc(static_cast<int>(static_cast<int64_t>(i) * m + j))] =
          static_cast<int64_t>(std::llround(cost(i, j) * scale));
    }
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
  OtPlan out;
  out.plan.resize(n, m);
  const double total = static_cast<double>(common);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      out.plan(i, j) = simplex.flow(graph.arc(static_cast<int>(static_cast<int64_t>(i) * m + j))) / total;
    }
  }
  // A plan that misses its marginals is a bug somewhere below: refuse it.
  const double row_error = (out.plan.rowwise().sum().array() - 1.0 / n).abs().maxCoeff();
  const double col_error = (out.plan.colwise().sum().array() - 1.0 / m).abs().maxCoeff();
  if (!out.plan.allFinite() || (out.plan.array() < 0.0).any() || row_error > 1e-9 || col_error > 1e-9) {
    throw std::runtime_error("ExactOtPlan: the plan is invalid (marginal error " +
                             hpn::internal::FormatValue(std::max(row_error, col_error)) + ").");
  }
  out.cost = (out.plan.array() * cost.array()).sum();
  return out;
}

double Wasserstein2(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) {
  return std::sqrt(ExactOtPlan(x0, x1).cost);
}

std::vector<std::pair<int, int>> SamplePairs(const OtPlan& plan, int count, std::mt19937_64& rng) {
  hpn::internal::CheckPositive("SamplePairs", "count", count);
  const int m = static_cast<int>(plan.plan.cols());
  // Cumulative mass over the row-major entries; a uniform draw picks one by bisection.
  std::vector<double> cumulative(plan.plan.size());
  double sum = 0.0;
  for (int64_t k = 0; k < plan.plan.size(); ++k) {
    sum += plan.plan(k / m, k % m);
    cumulative[k] = sum;
  }
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(count);
  for (int c = 0; c < count; ++c) {
    const double u = Uniform01(rng) * sum;
    const int64_t k = std::min<int64_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
        plan.plan.size() - 1);
    pairs.emplace_back(static_cast<int>(k / m), static_cast<int>(k % m));
  }
  return pairs;
}

}  // namespace hpn::models
