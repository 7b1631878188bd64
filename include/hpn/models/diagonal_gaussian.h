// hpn/models/diagonal_gaussian.h: the noise model of a prediction, N(0, diag(sigma^2)).
//
// Every dynamics and habit model carries one, fitted on held-out residuals, so the model
// gives a log-likelihood and not only a prediction (PROTOCOL §2):
//
//   log N(r; 0, diag(sigma^2)) = -|r / sigma|^2 / 2 + log_normalizer(),
//   log_normalizer() = -d/2 log(2 pi) - sum_i log sigma_i.
//
// The constant is kept: habit models of different operators have different sigma, and
// comparing operators (operator_id_top1) compares those constants too.
#ifndef HPN_MODELS_DIAGONAL_GAUSSIAN_H_
#define HPN_MODELS_DIAGONAL_GAUSSIAN_H_

#include <Eigen/Core>

namespace hpn::models {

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

  // One log-likelihood per column of residuals.
  Eigen::VectorXd LogLikelihood(const Eigen::MatrixXd& residuals) const;

 private:
  Eigen::VectorXd sigma_;
  double log_normalizer_ = 0.0;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_DIAGONAL_GAUSSIAN_H_
