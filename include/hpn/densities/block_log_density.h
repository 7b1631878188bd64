// hpn/densities/block_log_density.h: a habit's log-density log p(a | z, u) on column blocks,
// the shape the batched scorer consumes for every habit density (docs/method.md §2).
//
// Like a BlockPredictor (block_predictor.h) it reuses its buffers and is not
// thread-safe: each thread takes its own Clone(). The Gaussian habit is a mean predictor
// read through its noise model; the mixture habit a predictor of the network's raw output
// read through its MixtureHead.
//
//   std::unique_ptr<BlockLogDensity<float>> l = habits.MakeBlockLogDensity<float>(k);
//   l->Evaluate(states, commands, actions, log_density);
#ifndef HPN_DENSITIES_BLOCK_LOG_DENSITY_H_
#define HPN_DENSITIES_BLOCK_LOG_DENSITY_H_

#include <memory>

#include <Eigen/Core>

#include "hpn/densities/block_predictor.h"
#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/densities/mixture_head.h"

namespace hpn::densities {

template <typename Scalar>
class BlockLogDensity {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  virtual ~BlockLogDensity() = default;
  virtual std::unique_ptr<BlockLogDensity> Clone() const = 0;
  // log p(action_j | state_j, command_j) of every column j, in double, constants kept.
  virtual void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                        const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_density) = 0;
};

// log N(a; g(z, u), S): the mean predictor g and the noise model S.
template <typename Scalar>
class GaussianBlockLogDensity final : public BlockLogDensity<Scalar> {
 public:
  using Matrix = typename BlockLogDensity<Scalar>::Matrix;
  GaussianBlockLogDensity(std::unique_ptr<BlockPredictor<Scalar>> mean, DiagonalGaussian noise)
      : mean_(std::move(mean)), noise_(std::move(noise)) {}
  std::unique_ptr<BlockLogDensity<Scalar>> Clone() const override {
    return std::make_unique<GaussianBlockLogDensity>(mean_->Clone(), noise_);
  }
  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_density) override {
    residual_ = actions - mean_->Predict(states, commands);  // r = a - g(z, u)
    log_density = noise_.LogDensityBlock(residual_);
  }

 private:
  std::unique_ptr<BlockPredictor<Scalar>> mean_;
  DiagonalGaussian noise_;
  Matrix residual_;
};

// The mixture of MixtureHead over a network's raw output y(z, u), evaluated in double
// (its exponentials and logarithms lose too much in float).
template <typename Scalar>
class MixtureBlockLogDensity final : public BlockLogDensity<Scalar> {
 public:
  using Matrix = typename BlockLogDensity<Scalar>::Matrix;
  MixtureBlockLogDensity(std::unique_ptr<BlockPredictor<Scalar>> raw, MixtureHead head)
      : raw_(std::move(raw)), head_(std::move(head)) {}
  std::unique_ptr<BlockLogDensity<Scalar>> Clone() const override {
    return std::make_unique<MixtureBlockLogDensity>(raw_->Clone(), head_);
  }
  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_density) override {
    log_density = head_.LogDensityBlock(raw_->Predict(states, commands).template cast<double>(),
                                        actions.template cast<double>());
  }

 private:
  std::unique_ptr<BlockPredictor<Scalar>> raw_;
  MixtureHead head_;
};

}  // namespace hpn::densities

#endif  // HPN_DENSITIES_BLOCK_LOG_DENSITY_H_
