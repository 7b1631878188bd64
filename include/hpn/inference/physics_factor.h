// hpn/inference/physics_factor.h: the physics factor of docs/method.md §2.
//
//   l_phys(z, a) = log N(z'; f(z, a), S_f)
//   raw residual   r = f(z, a) - z'
//   whitened       w = S_f^{-1/2} r                 (S_f: f's noise model)
//   l_phys         = -|w|^2 / 2 + log_normalizer()
//
// One residual, read in two modes that cannot disagree about the model:
//   * PhysicsFactor, one target z': the whitened operator() templated on T (double or
//     ceres::Jet) that the Ceres and Ipopt past problems minimise (MakeCostFunction in
//     factors.h), and LogLikelihood(factor, z, a);
//   * BatchedPhysicsFactor<Scalar>, a column block of candidates with one z' each: the
//     reverse scorer's kernel, f evaluated once per block (folded, float32 or float64).
// Both whiten, take Mahalanobis distances and add the constant through the noise model
// (hpn/densities/diagonal_gaussian.h), the one place that arithmetic is written.
//
//   hpn::inference::PhysicsFactor phys(f, next_state);        // f: any Dynamics
//   double l = hpn::inference::LogLikelihood(phys, state.data(), action.data());
#ifndef HPN_INFERENCE_PHYSICS_FACTOR_H_
#define HPN_INFERENCE_PHYSICS_FACTOR_H_

#include <memory>

#include <Eigen/Core>

#include "hpn/inference/gaussian_factor.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

class PhysicsFactor : public GaussianFactor<PhysicsFactor> {
 public:
  // With f's own noise model, or another (e.g. a widened one). Throws
  // std::invalid_argument on sizes that disagree with f, std::domain_error on a
  // non-finite next_state.
  PhysicsFactor(DynamicsView dynamics, Eigen::VectorXd next_state)
      : PhysicsFactor(dynamics, std::move(next_state), dynamics.noise()) {}
  PhysicsFactor(DynamicsView dynamics, Eigen::VectorXd next_state, densities::DiagonalGaussian noise)
      : GaussianFactor(std::move(noise)), dynamics_(dynamics), next_state_(std::move(next_state)) {
    constexpr const char* kFunction = "PhysicsFactor";
    hpn::internal::CheckSizeMatch(kFunction, "next_state", next_state_.size(), "state_dim()", dynamics.state_dim());
    hpn::internal::CheckSizeMatch(kFunction, "the noise model's dim()", num_residuals(), "state_dim()",
                                  dynamics.state_dim());
    hpn::internal::CheckAllFinite(kFunction, "next_state", next_state_);
  }

  int state_dim() const { return dynamics_.state_dim(); }
  int action_dim() const { return dynamics_.action_dim(); }
  const DynamicsView& dynamics() const { return dynamics_; }
  const Eigen::VectorXd& next_state() const { return next_state_; }

  // r = f(state, action) - next_state.
  template <typename T>
  bool Residual(const T* state, const T* action, T* residual) const {
    dynamics_.Predict(state, action, residual);
    for (int i = 0; i < num_residuals(); ++i) residual[i] -= next_state_[i];
    return true;
  }
 private:
  DynamicsView dynamics_;
  Eigen::VectorXd next_state_;
};

// The same factor for a column block of candidates, each column with its own target:
// l_phys and |w|^2 (the feasible set's statistic) of every column. Holds its own buffers,
// so it is not thread-safe: each thread copies the factor.
template <typename Scalar>
class BatchedPhysicsFactor : public BatchedGaussianFactor<Scalar> {
 public:
  using Matrix = typename BatchedGaussianFactor<Scalar>::Matrix;

  explicit BatchedPhysicsFactor(DynamicsView dynamics)
      : BatchedGaussianFactor<Scalar>(dynamics.MakeBlockPredictor<Scalar>(), dynamics.noise()) {}

  // states, actions, next_states: one candidate per column. Writes |w|^2 and l_phys of
  // every column.
  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& actions,
                const Eigen::Ref<const Matrix>& next_states, Eigen::Ref<Eigen::VectorXd> mahalanobis2,
                Eigen::Ref<Eigen::VectorXd> log_likelihood) {
    this->residual_ = this->predictor_->Predict(states, actions) - next_states;  // r = f(z, a) - z'
    mahalanobis2 = this->noise_.Mahalanobis2Block(this->residual_);
    log_likelihood = this->noise_.LogDensityOfMahalanobis2(mahalanobis2.array().eval()).matrix();
  }
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_PHYSICS_FACTOR_H_
