#include "hpn/models/diagonal_gaussian.h"

#include <cmath>
#include <numbers>
#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

DiagonalGaussian::DiagonalGaussian(Eigen::VectorXd sigma) : sigma_(std::move(sigma)) {
  for (int i = 0; i < sigma_.size(); ++i) {
    if (!(sigma_[i] > 0.0) || !std::isfinite(sigma_[i])) {
      hpn::internal::ThrowDomainError(
          "DiagonalGaussian", "sigma[" + std::to_string(i) + "] is " +
                                  hpn::internal::FormatValue(sigma_[i]) +
                                  ", but must be positive and finite.");
    }
  }
  log_normalizer_ = -0.5 * sigma_.size() * std::log(2.0 * std::numbers::pi) -
                    sigma_.array().log().sum();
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

Eigen::VectorXd DiagonalGaussian::LogLikelihood(const Eigen::MatrixXd& residuals) const {
  hpn::internal::CheckSizeMatch("DiagonalGaussian::LogLikelihood", "residuals.rows()",
                                residuals.rows(), "dim()", dim());
  return (-0.5 * (residuals.array().colwise() / sigma_.array()).square().colwise().sum() +
          log_normalizer_)
      .transpose();
}

}  // namespace hpn::models
