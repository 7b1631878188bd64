#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/inference/feasible_set.h"

namespace hpn::models {
namespace {

TEST(DiagonalGaussian, LogDensityIsTheProductOfNormalDensities) {
  const Eigen::Vector3d sigma(0.1, 2.0, 0.5), r(0.05, -1.0, 0.7);
  const densities::DiagonalGaussian noise(sigma);
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) expected += std::log(boost::math::pdf(boost::math::normal(0.0, sigma[i]), r[i]));
  EXPECT_NEAR(noise.LogDensity(r), expected, 1e-12);
  EXPECT_NEAR(noise.log_normalizer(), -1.5 * std::log(2 * M_PI) - std::log(0.1 * 2.0 * 0.5), 1e-12);
  EXPECT_NEAR(noise.Mahalanobis2(r), 0.25 + 0.25 + 1.96, 1e-12);
}

TEST(DiagonalGaussian, WhitenBlockAndBatchedLogDensityAgreeWithOneResidual) {
  const densities::DiagonalGaussian noise(Eigen::Vector2d(0.3, 0.04));
  Eigen::MatrixXd residuals(2, 3);
  residuals << 0.1, -0.2, 0.0, 0.01, 0.02, -0.05;
  const Eigen::VectorXd batch = noise.LogLikelihood(residuals);
  const Eigen::VectorXd m2 = noise.Mahalanobis2Block(residuals);
  const Eigen::VectorXd m2_float = noise.Mahalanobis2Block(Eigen::MatrixXf(residuals.cast<float>()));
  Eigen::MatrixXd whitened = residuals;
  noise.WhitenBlock(whitened);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(batch[c], noise.LogDensity(residuals.col(c)), 1e-12);
    EXPECT_NEAR(m2[c], whitened.col(c).squaredNorm(), 1e-12);
    EXPECT_NEAR(m2_float[c], m2[c], 1e-5 * (1 + m2[c]));
    double w[2];
    noise.Whiten(residuals.col(c).data(), w);
    EXPECT_DOUBLE_EQ(w[0], whitened(0, c));
    EXPECT_DOUBLE_EQ(w[1], whitened(1, c));
  }
}

TEST(DiagonalGaussian, FitsTheRootMeanSquareAndRefusesBadSigma) {
  Eigen::MatrixXd residuals(2, 4);
  residuals << 1, -1, 1, -1, 0, 0, 0, 0;
  const densities::DiagonalGaussian fit = densities::DiagonalGaussian::FitToResiduals(residuals, 1e-6);
  EXPECT_DOUBLE_EQ(fit.sigma()[0], 1.0);
  EXPECT_DOUBLE_EQ(fit.sigma()[1], 1e-6);  // floored: an exact fit gives no infinite density
  EXPECT_THROW(densities::DiagonalGaussian(Eigen::Vector2d(1.0, 0.0)), std::domain_error);
  EXPECT_THROW(densities::DiagonalGaussian(Eigen::Vector2d(1.0, std::nan(""))), std::domain_error);
  EXPECT_THROW(densities::DiagonalGaussian::FitToResiduals(Eigen::MatrixXd(2, 0)), std::invalid_argument);
}

TEST(FeasibleSet, IsTheChiSquareRegion) {
  const inference::FeasibleSet f(7, 0.99);
  const double radius2 = boost::math::quantile(boost::math::chi_squared(7), 0.99);
  EXPECT_NEAR(f.radius2(), radius2, 1e-12);
  EXPECT_TRUE(f.Contains(radius2));
  EXPECT_FALSE(f.Contains(radius2 * 1.0001));
  EXPECT_TRUE(f.Contains(radius2 * 1.0001, radius2 * 0.001));
  EXPECT_THROW(inference::FeasibleSet(0), std::domain_error);
  EXPECT_THROW(inference::FeasibleSet(3, 1.0), std::domain_error);
}

}  // namespace
}  // namespace hpn::models
