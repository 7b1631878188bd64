// hpn/models/flows/linear_assignment.h: the minimum-cost assignment of n rows to m >= n columns.
//
// With n = m and uniform weights the exact OT plan is a permutation (Birkhoff), so this
// is the fast exact solver behind ExactOtPlan for equal minibatches. Shortest augmenting
// paths with dual potentials (Jonker & Volgenant 1987, in the form of Crouse 2016, as
// SciPy's linear_sum_assignment), started from a column reduction; the scan over columns
// is vectorised, since at minibatch sizes it is the whole cost.
//
//   std::vector<int> column_of_row = hpn::models::SolveLinearAssignment(cost);
#ifndef HPN_MODELS_LINEAR_ASSIGNMENT_H_
#define HPN_MODELS_LINEAR_ASSIGNMENT_H_

#include <vector>

#include <Eigen/Core>

namespace hpn::models {

using RowMajorMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// column_of_row[i] for each row i, distinct columns, minimising sum_i cost(i, column_of_row[i]).
// Throws std::invalid_argument if there are no rows or more rows than columns,
// std::domain_error for a non-finite cost.
std::vector<int> SolveLinearAssignment(const RowMajorMatrixXd& cost);

}  // namespace hpn::models

#endif  // HPN_MODELS_LINEAR_ASSIGNMENT_H_
