// hpn/densities/diagonal_gaussian.h: the noise model of a prediction, N(0, diag(sigma^2)).
//
// Every dynamics and habit model carries one, fitted on held-out residuals, so the model
// gives a log-likelihood and not only a prediction (docs/method.md §2). It is the one place
// where hpn's Gaussian arithmetic lives; the factors, the batched scorer, the Ceres and
// Ipopt problems and the feasibility test all go through it:
//
//   whitened residual      w = r / sigma                       Whiten, WhitenBlock
//   squared Mahalanobis    m2 = |r / sigma|^2                  Mahalanobis2(Block)
//   log-density            log N(r; 0, diag(sigma^2)) = -m2 / 2 + log_normalizer()
//   log_normalizer()       -d/2 log(2 pi) - sum_i log sigma_i
//
// The constant is kept: habit models of different operators have different sigma, and
// comparing operators (operator_id_top1) compares those constants too. A full covariance
// or a flow density would offer the same members (whiten, m2, log-density).
//
//   hpn::densities::DiagonalGaussian noise(sigma);
//   double l = noise.LogDensity(residual);
#ifndef HPN_DENSITIES_DIAGONAL_GAUSSIAN_H_
#define HPN_DENSITIES_DIAGONAL_GAUSSIAN_H_

#include <Eigen/Core>

namespace hpn::densities {

class DiagonalGaussian {
 public:
  DiagonalGaussian() = default;
  // Throws std::domain_error if a sigma is not positive and finite.
  explicit DiagonalGaussian(Eigen::VectorXd sigma);

  // Root mean square of residuals (one per column) per dimension, floored at
  // min_sigma so an exactly fitted dimension cannot give infinite likelihoods.
  static DiagonalGaussian FitToResiduals(const Eigen::MatrixXd& residuals,
                                         double min_sigma = 1e-9);

  int dim() const { return static_cast<int>(sigma_.size()); }
  const Eigen::VectorXd& sigma() const { return sigma_; }
  double log_normalizer() const { return log_normalizer_; }

  // w_i = r_i / sigma_i for one residual; T may be ceres::Jet. `whitened` may alias `residual`.
  template <typename T>
  void Whiten(const T* residual, T* whitened) const {
    for (int i = 0; i < dim(); ++i) whitened[i] = residual[i] * inverse_sigma_[i];
  }
  // The same in place for a column block of residuals (dim x N), in float or double.
  template <typename Derived>
  void WhitenBlock(Eigen::MatrixBase<Derived>& residuals) const {
    using Scalar = typename Derived::Scalar;
    residuals.array().colwise() *= inverse_sigma_.template cast<Scalar>().array();
  }

  double Mahalanobis2(const Eigen::VectorXd& residual) const;
  // |r / sigma|^2 of every column of a block (dim x N), in double whatever the block's scalar.
  template <typename Derived>
  Eigen::VectorXd Mahalanobis2Block(const Eigen::MatrixBase<Derived>& residuals) const {
    using Scalar = typename Derived::Scalar;
    return (residuals.array().colwise() * inverse_sigma_.template cast<Scalar>().array())
        .square()
        .colwise()
        .sum()
        .template cast<double>()
        .transpose();
  }

  // -m2 / 2 + log_normalizer(): the log-density given the squared Mahalanobis distance,
  // for one (double) or many (Eigen::ArrayXd) residuals.
  template <typename T>
  T LogDensityOfMahalanobis2(const T& mahalanobis2) const {
    return -0.5 * mahalanobis2 + log_normalizer_;
  }
  double LogDensity(const Eigen::VectorXd& residual) const { return LogDensityOfMahalanobis2(Mahalanobis2(residual)); }
  // The same for one residual of dim() entries; T may be ceres::Jet.
  template <typename T>
  T LogDensityOfResidual(const T* residual) const {
    T mahalanobis2(0.0);
    for (int i = 0; i < dim(); ++i) mahalanobis2 += residual[i] * inverse_sigma_[i] * (residual[i] * inverse_sigma_[i]);
    return T(-0.5) * mahalanobis2 + T(log_normalizer_);
  }
  // One log-density per column of a block, in double (the scorer's batched mode).
  template <typename Derived>
  Eigen::VectorXd LogDensityBlock(const Eigen::MatrixBase<Derived>& residuals) const {
    return LogDensityOfMahalanobis2(Eigen::ArrayXd(Mahalanobis2Block(residuals))).matrix();
  }
  // One log-likelihood per column of residuals.
  Eigen::VectorXd LogLikelihood(const Eigen::MatrixXd& residuals) const;

 private:
  Eigen::VectorXd sigma_;
  Eigen::VectorXd inverse_sigma_;
  double log_normalizer_ = 0.0;
};

}  // namespace hpn::densities

#endif  // HPN_DENSITIES_DIAGONAL_GAUSSIAN_H_
