#include "hpn/models/flows/linear_assignment.h"

#include <limits>
#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

std::vector<int> SolveLinearAssignment(const RowMajorMatrixXd& cost) {
  constexpr const char* kFunction = "SolveLinearAssignment";
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  if (n == 0) hpn::internal::ThrowInvalidArgument(kFunction, "the cost matrix has no rows.");
  if (n > m) {
    hpn::internal::ThrowInvalidArgument(kFunction, "the cost matrix has " + std::to_string(n) +
                                                       " rows but only " + std::to_string(m) +
                                                       " columns; transpose it.");
  }
  hpn::internal::CheckAllFinite(kFunction, "cost", cost);
  constexpr double kInf = std::numeric_limits<double>::infinity();

  // Duals u (rows), v (columns) with cost - u - v >= 0, tight on assigned pairs.
  Eigen::ArrayXd u = Eigen::ArrayXd::Zero(n), v = Eigen::ArrayXd::Zero(m);
  std::vector<int> column_of_row(n, -1), row_of_column(m, -1);
  // Column reduction: each column's cheapest row takes it if that row is still free. Only
  // for n = m: with spare columns, those left unassigned must keep equal potentials.
  if (n == m) {
    // The cheapest row of every column, scanning rows (the matrix is row-major).
    Eigen::ArrayXd cheapest = Eigen::ArrayXd::Constant(m, std::numeric_limits<double>::infinity());
    Eigen::ArrayXd cheapest_row = Eigen::ArrayXd::Zero(m);
    for (int i = 0; i < n; ++i) {
      const Eigen::Map<const Eigen::ArrayXd> row_cost(cost.data() + static_cast<int64_t>(i) * m, m);
      const auto better = row_cost < cheapest;
      cheapest_row = better.select(static_cast<double>(i), cheapest_row);
      cheapest = better.select(row_cost, cheapest);
    }
    v = cheapest;
    for (int j = 0; j < m; ++j) {
      const int row = static_cast<int>(cheapest_row[j]);
      if (column_of_row[row] == -1) {
        column_of_row[row] = j;
        row_of_column[j] = row;
      }
    }
  }

  // Per augmentation: shortest reduced path lengths to each column, the row each was
  // reached from (as double, so the scan stays in one vector type), and the scanned
  // columns' offsets (-inf, so they never improve again).
  Eigen::ArrayXd path_length(m), reached_from(m), offset(m);
  std::vector<int> scanned;
  std::vector<double> scanned_length;
  for (int start = 0; start < n; ++start) {
    if (column_of_row[start] != -1) continue;
    path_length.setConstant(kInf);
    offset = v;
    scanned.clear();
    scanned_length.clear();
    double min_length = 0.0;
    int row = start, sink = -1;
    while (sink == -1) {
      const Eigen::Map<const Eigen::ArrayXd> row_cost(cost.data() + static_cast<int64_t>(row) * m, m);
      const auto reduced = (min_length - u[row] + row_cost) - offset;
      const auto better = reduced < path_length;
      reached_from = better.select(static_cast<double>(row), reached_from);
      path_length = better.select(reduced, path_length);
      min_length = path_length.minCoeff();
      if (min_length == kInf) {
        throw std::runtime_error(std::string(kFunction) + ": no augmenting path (a bug: costs are finite).");
      }
      int column = 0;
      while (path_length[column] != min_length) ++column;
      scanned.push_back(column);
      scanned_length.push_back(min_length);
      offset[column] = -kInf;
      path_length[column] = kInf;
      if (row_of_column[column] == -1) {
        sink = column;
      } else {
        row = row_of_column[column];
      }
    }
    // Dual update keeps feasibility and makes the new path tight.
    u[start] += min_length;
    for (size_t k = 0; k < scanned.size(); ++k) {
      const int column = scanned[k];
      v[column] -= min_length - scanned_length[k];
      if (row_of_column[column] != -1) u[row_of_column[column]] += min_length - scanned_length[k];
    }
    // Augment along the path back to the start row.
    for (int column = sink;;) {
      const int from = static_cast<int>(reached_from[column]);
      row_of_column[column] = from;
      std::swap(column_of_row[from], column);
      if (from == start) break;
    }
  }
  return column_of_row;
}

}  // namespace hpn::models
