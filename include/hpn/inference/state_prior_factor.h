// hpn/inference/state_prior_factor.h: an optional state prior over candidate pasts
// (docs/method.md §2), a Gaussian around a reference state.
//
//   l_prior(z) = log N(z; z_ref, diag(sigma^2)),   w = (z - z_ref) / sigma
//
// The MAP past uses it to stay near a reference (e.g. z' itself: pasts are one step of
// motion away); the scorer reads the same factor when its log joint includes a prior.
#ifndef HPN_INFERENCE_STATE_PRIOR_FACTOR_H_
#define HPN_INFERENCE_STATE_PRIOR_FACTOR_H_

#include <Eigen/Core>

#include "hpn/inference/gaussian_factor.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

class StatePriorFactor : public GaussianFactor<StatePriorFactor> {
 public:
  // sigma: one scale per state dimension, positive. Throws std::invalid_argument for
  // sizes that disagree, std::domain_error for a non-finite reference or a bad sigma.
  StatePriorFactor(Eigen::VectorXd reference, Eigen::VectorXd sigma)
      : GaussianFactor(models::DiagonalGaussian(std::move(sigma))), reference_(std::move(reference)) {
    hpn::internal::CheckSizeMatch("StatePriorFactor", "sigma", num_residuals(), "reference", reference_.size());
    hpn::internal::CheckAllFinite("StatePriorFactor", "reference", reference_);
  }
  // The same scale for every dimension.
  StatePriorFactor(Eigen::VectorXd reference, double sigma)
      : StatePriorFactor(reference, Eigen::VectorXd::Constant(reference.size(), sigma)) {}

  const Eigen::VectorXd& reference() const { return reference_; }

  // r = state - reference; the action is not read (the prior is over z alone).
  template <typename T>
  bool Residual(const T* state, const T* /*action*/, T* residual) const {
    for (int i = 0; i < num_residuals(); ++i) residual[i] = state[i] - reference_[i];
    return true;
  }
 private:
  Eigen::VectorXd reference_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_STATE_PRIOR_FACTOR_H_
