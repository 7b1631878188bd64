#include "hpn/densities/diagonal_gaussian.h"

#include <cmath>
#include <numbers>
#include <string>

#include "hpn/internal/check.h"

namespace hpn::densities {

DiagonalGaussian::DiagonalGaussian(Eigen::VectorXd sigma) : sigma_(std::move(sigma)) {
  for (int i = 0; i < sigma_.size(); ++i) {
    if (!(sigma_[i] > 0.0) || !std::isfinite(sigma_[i])) {
      hpn::internal::ThrowDomainError("DiagonalGaussian", "sigma[" + std::to_string(i) + "]",
                                      "is " + hpn::internal::FormatValue(sigma_[i]) +
                                          ", but must be positive and finite.");
    }
  }
  inverse_sigma_ = sigma_.cwiseInverse();
  // The Gaussian's log normalising constant: the only place hpn writes it.
  log_normalizer_ = -0.5 * sigma_.size() * std::log(2.0 * std::numbers::pi) - sigma_.array().log().sum();
}

DiagonalGaussian DiagonalGaussian::FitToResiduals(const Eigen::MatrixXd& residuals,
                                                  double min_sigma) {
  if (residuals.cols() == 0) {
    hpn::internal::ThrowInvalidArgument("DiagonalGaussian::FitToResiduals",
                                        "residuals has no columns.");
  }
  hpn::internal::CheckAllFinite("DiagonalGaussian::FitToResiduals", "residuals", residuals);
  const Eigen::VectorXd rms =
      (residuals.array().square().rowwise().sum() / static_cast<double>(residuals.cols()))
          .sqrt();
  return DiagonalGaussian(rms.cwiseMax(min_sigma));
}

double DiagonalGaussian::Mahalanobis2(const Eigen::VectorXd& residual) const {
  hpn::internal::CheckSizeMatch("DiagonalGaussian::Mahalanobis2", "residual", residual.size(), "dim()", dim());
  return residual.cwiseProduct(inverse_sigma_).squaredNorm();
}

Eigen::VectorXd DiagonalGaussian::LogLikelihood(const Eigen::MatrixXd& residuals) const {
  hpn::internal::CheckSizeMatch("DiagonalGaussian::LogLikelihood", "residuals.rows()",
                                residuals.rows(), "dim()", dim());
  return LogDensityBlock(residuals);
}

}  // namespace hpn::densities
