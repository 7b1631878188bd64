// hpn/inference/gaussian_factor.h: the physics factor's form -- a raw residual r, read
// through a Gaussian noise model (densities::DiagonalGaussian). The habit and state-prior
// factors read their Gaussian kinds the same way and their other densities through
// log_density_residual.h.
//
//   w = S^{-1/2} r                              operator(), for Ceres (T = double or Jet)
//   l = -|w|^2 / 2 + log_normalizer()           LogLikelihood (factors.h)
//
// A factor derives from GaussianFactor<Itself> and defines Residual(state, action, r);
// a batched factor derives from BatchedGaussianFactor<Scalar> and evaluates its residual
// for a column block of candidates with its predictor.
#ifndef HPN_INFERENCE_GAUSSIAN_FACTOR_H_
#define HPN_INFERENCE_GAUSSIAN_FACTOR_H_

#include <memory>

#include <Eigen/Core>

#include "hpn/densities/block_predictor.h"
#include "hpn/densities/diagonal_gaussian.h"

namespace hpn::inference {

template <typename Derived>
class GaussianFactor {
 public:
  int num_residuals() const { return noise_.dim(); }
  const densities::DiagonalGaussian& noise() const { return noise_; }
  double log_normalizer() const { return noise_.log_normalizer(); }

  // w = S^{-1/2} r; false where the residual is undefined (Ceres then steps back).
  template <typename T>
  bool operator()(const T* state, const T* action, T* whitened) const {
    if (!static_cast<const Derived&>(*this).Residual(state, action, whitened)) return false;
    noise_.Whiten(whitened, whitened);
    return true;
  }

 protected:
  explicit GaussianFactor(densities::DiagonalGaussian noise) : noise_(std::move(noise)) {}

 private:
  densities::DiagonalGaussian noise_;
};

// A model's predictor (one thread's: copies clone it), the noise model and a residual
// buffer, for the batched factors.
template <typename Scalar>
class BatchedGaussianFactor {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  const densities::DiagonalGaussian& noise() const { return noise_; }

 protected:
  BatchedGaussianFactor(std::unique_ptr<densities::BlockPredictor<Scalar>> predictor, densities::DiagonalGaussian noise)
      : predictor_(std::move(predictor)), noise_(std::move(noise)) {}
  BatchedGaussianFactor(const BatchedGaussianFactor& other)
      : predictor_(other.predictor_->Clone()), noise_(other.noise_) {}
  BatchedGaussianFactor& operator=(const BatchedGaussianFactor&) = delete;

  std::unique_ptr<densities::BlockPredictor<Scalar>> predictor_;
  densities::DiagonalGaussian noise_;
  Matrix residual_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_GAUSSIAN_FACTOR_H_
