#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include "hpn/models/flows/linear_assignment.h"
#include "hpn/rng.h"

namespace hpn::models {
namespace {

double BruteForce(const RowMajorMatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  std::vector<int> columns(m);
  std::iota(columns.begin(), columns.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // every ordered choice of n distinct columns appears among the permutations of m
    double c = 0;
    for (int i = 0; i < n; ++i) c += cost(i, columns[i]);
    best = std::min(best, c);
  } while (std::next_permutation(columns.begin(), columns.end()));
  return best;
}

double Total(const RowMajorMatrixXd& cost, const std::vector<int>& column) {
  double c = 0;
  for (int i = 0; i < static_cast<int>(column.size()); ++i) c += cost(i, column[i]);
  return c;
}

TEST(SolveLinearAssignment, MatchesBruteForce) {
  std::mt19937_64 rng(3);
  for (auto [n, m] : {std::pair{5, 5}, std::pair{4, 7}, std::pair{7, 7}}) {
    for (int trial = 0; trial < 5; ++trial) {
      RowMajorMatrixXd cost = RowMajorMatrixXd::NullaryExpr(n, m, [&] { return Uniform01(rng); });
      if (trial == 0) cost = cost.array().round();  // many ties
      const std::vector<int> column = SolveLinearAssignment(cost);
      std::vector<int> sorted = column;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "a column used twice";
      EXPECT_NEAR(Total(cost, column), BruteForce(cost), 1e-12) << n << "x" << m << " trial " << trial;
    }
  }
}

TEST(SolveLinearAssignment, HandlesNegativeCosts) {
  RowMajorMatrixXd cost(3, 3);
  cost << -1, -5, 0, -2, 0, -9, 4, 1, -1;
  EXPECT_DOUBLE_EQ(Total(cost, SolveLinearAssignment(cost)), BruteForce(cost));
}

TEST(SolveLinearAssignment, RefusesBadInput) {
  EXPECT_THROW(SolveLinearAssignment(RowMajorMatrixXd(0, 3)), std::invalid_argument);
  EXPECT_THROW(SolveLinearAssignment(RowMajorMatrixXd::Zero(3, 2)), std::invalid_argument);
  RowMajorMatrixXd cost = RowMajorMatrixXd::Zero(2, 2);
  cost(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SolveLinearAssignment(cost), std::domain_error);
}

}  // namespace
}  // namespace hpn::models
