// Checks a Ceres cost function's Jacobians against central differences, through
// CostFunction::Evaluate with plain arrays: ceres::GradientChecker hands back Eigen
// matrices allocated inside libceres, whose alignment differs from hpn's
// (EIGEN_MAX_ALIGN_BYTES=64, src/CMakeLists.txt), so it cannot be used here.
#ifndef HPN_TESTS_COST_CHECK_H_
#define HPN_TESTS_COST_CHECK_H_

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hpn::testing {

// blocks: the parameter values, one vector per parameter block (changed and restored).
inline void ExpectJacobiansMatchCentralDifferences(const ceres::CostFunction& cost, std::vector<std::vector<double>> blocks,
                                                   double step = 1e-6, double tolerance = 1e-5) {
  const int residuals = cost.num_residuals();
  std::vector<const double*> parameters;
  for (const auto& b : blocks) parameters.push_back(b.data());
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  for (const auto& b : blocks) jacobians.emplace_back(residuals * b.size());
  for (auto& j : jacobians) jacobian_pointers.push_back(j.data());
  std::vector<double> r(residuals), plus(residuals), minus(residuals);
  ASSERT_TRUE(cost.Evaluate(parameters.data(), r.data(), jacobian_pointers.data()));
  for (size_t b = 0; b < blocks.size(); ++b) {
    const int size = static_cast<int>(blocks[b].size());
    for (int j = 0; j < size; ++j) {
      const double saved = blocks[b][j];
      blocks[b][j] = saved + step;
      cost.Evaluate(parameters.data(), plus.data(), nullptr);
      blocks[b][j] = saved - step;
      cost.Evaluate(parameters.data(), minus.data(), nullptr);
      blocks[b][j] = saved;
      for (int i = 0; i < residuals; ++i) {
        const double numeric = (plus[i] - minus[i]) / (2 * step);
        const double analytic = jacobians[b][i * size + j];  // row-major: residual x parameter
        EXPECT_NEAR(analytic, numeric, tolerance * (1 + std::abs(numeric)))
            << "block " << b << " residual " << i << " parameter " << j;
      }
    }
  }
}

}  // namespace hpn::testing

#endif  // HPN_TESTS_COST_CHECK_H_
