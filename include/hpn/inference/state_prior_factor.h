// hpn/inference/state_prior_factor.h: the optional state prior over candidate pasts
// (docs/method.md §2), of one of two kinds:
//
//   around a reference   l_prior(z) = log N(z; z_ref, diag(sigma^2)),   w = (z - z_ref) / sigma
//                        (the MAP generator's pull towards z': pasts are one step of
//                        motion away)
//   a learned density    l_prior(z) = log p(z), densities::StateDensity (a mixture over the
//                        training states), w = sqrt(2 (c - l_prior)) (log_density_residual.h)
//
// In both l_prior = -|w|^2 / 2 + log_normalizer(), so the MAP past and the scorer, which
// reads the same density (CandidateScorer's state prior), optimise one objective.
#ifndef HPN_INFERENCE_STATE_PRIOR_FACTOR_H_
#define HPN_INFERENCE_STATE_PRIOR_FACTOR_H_

#include <Eigen/Core>

#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/densities/state_density.h"
#include "hpn/inference/log_density_residual.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

class StatePriorFactor {
 public:
  // sigma: one scale per state dimension, positive. Throws std::invalid_argument for
  // sizes that disagree, std::domain_error for a non-finite reference or a bad sigma.
  StatePriorFactor(Eigen::VectorXd reference, Eigen::VectorXd sigma)
      : noise_(std::move(sigma)), reference_(std::move(reference)), constant_(noise_.log_normalizer()) {
    hpn::internal::CheckSizeMatch("StatePriorFactor", "sigma", noise_.dim(), "reference", reference_.size());
    hpn::internal::CheckAllFinite("StatePriorFactor", "reference", reference_);
  }
  // The same scale for every dimension.
  StatePriorFactor(Eigen::VectorXd reference, double sigma)
      : StatePriorFactor(reference, Eigen::VectorXd::Constant(reference.size(), sigma)) {}
  // A learned density over states; it must outlive the factor.
  explicit StatePriorFactor(const densities::StateDensity& density)
      : density_(&density), constant_(LogDensityConstant(density.LogDensityBound())) {}

  int state_dim() const { return density_ != nullptr ? density_->dim() : noise_.dim(); }
  int num_residuals() const { return density_ != nullptr ? 1 : noise_.dim(); }
  double log_normalizer() const { return constant_; }
  bool is_density() const { return density_ != nullptr; }
  const Eigen::VectorXd& reference() const { return reference_; }  // empty for a learned density

  // w at the state; the action is not read (the prior is over z alone).
  template <typename T>
  bool operator()(const T* state, const T* /*action*/, T* whitened) const {
    if (density_ != nullptr) return LogDensityResidual(density_->LogDensity(state), constant_, whitened);
    for (int i = 0; i < noise_.dim(); ++i) whitened[i] = state[i] - reference_[i];  // r = z - z_ref
    noise_.Whiten(whitened, whitened);
    return true;
  }

 private:
  densities::DiagonalGaussian noise_;
  Eigen::VectorXd reference_;
  const densities::StateDensity* density_ = nullptr;
  double constant_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_STATE_PRIOR_FACTOR_H_
