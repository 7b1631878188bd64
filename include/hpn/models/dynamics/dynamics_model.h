// hpn/models/dynamics/dynamics_model.h: learned physics f(state, action) -> next state, with the
// diagonal Gaussian noise S_f that makes it a likelihood (docs/method.md §1-2).
//
//   linear     z' = W [z; a] + b
//   mlp        z' = MLP([z; a])
//   residual   z' = z + MLP([z; a])
//
// each between input and output normalisers (RegressionNetwork). The noise scale is
// fitted on held-out residuals by FitDynamicsModel (dynamics_training.h).
//
//   l_phys = log N(z'; f(z, a), diag(sigma^2)) = model.LogLikelihood(states, actions, next)
#ifndef HPN_MODELS_DYNAMICS_MODEL_H_
#define HPN_MODELS_DYNAMICS_MODEL_H_

#include <random>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/block_predictor.h"
#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/internal/enum_names.h"
#include "hpn/models/networks/folded_predictor.h"
#include "hpn/models/networks/regression_network.h"

namespace hpn::models {

enum class DynamicsKind { kLinear, kMlp, kResidual };

HPN_ENUM_NAMES(DynamicsKind, ParseDynamicsKind, "dynamics model", {DynamicsKind::kLinear, "linear"}, {DynamicsKind::kMlp, "mlp"}, {DynamicsKind::kResidual, "residual"})

struct DynamicsSpec {
  DynamicsKind kind = DynamicsKind::kResidual;
  std::vector<int> hidden = {256, 256};   // ignored for kLinear
  Activation activation = Activation::kTanh;
};

class DynamicsModel {
 public:
  DynamicsModel() = default;
  DynamicsModel(int state_dim, int action_dim, const DynamicsSpec& spec, std::mt19937_64& rng);

  int state_dim() const { return state_dim_; }
  int action_dim() const { return action_dim_; }
  const DynamicsSpec& spec() const { return spec_; }
  const RegressionNetwork& network() const { return network_; }
  RegressionNetwork& mutable_network() { return network_; }
  const densities::DiagonalGaussian& noise() const { return noise_; }
  void set_noise(densities::DiagonalGaussian noise);

  // [state; action], one transition per column.
  static Eigen::MatrixXd Inputs(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions);

  // One transition; T may be ceres::Jet.
  template <typename T>
  void Predict(const T* state, const T* action, T* next_state) const {
    std::vector<T> x(state, state + state_dim_);
    x.insert(x.end(), action, action + action_dim_);
    network_.Predict(x.data(), next_state);
  }

  // states: state_dim x N, actions: action_dim x N -> state_dim x N.
  Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;

  // f on column blocks (states, actions) in float or double, folded, with an analytic
  // Jacobian: the batched scorer's and the batched inverse dynamics' evaluation.
  template <typename Scalar>
  std::unique_ptr<densities::BlockPredictor<Scalar>> MakeBlockPredictor() const {
    return MakeFoldedPredictor<Scalar>(network_);
  }

  // log N(next_state; f(state, action), S_f), one per column. Throws
  // std::invalid_argument on size mismatch, std::domain_error on non-finite input.
  Eigen::VectorXd LogLikelihood(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                                const Eigen::MatrixXd& next_states) const;

  // mean over columns of |f(z, a) - z'|^2 (docs/method.md §3, MSE_true).
  double MeanSquaredError(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                          const Eigen::MatrixXd& next_states) const;

 private:
  int state_dim_ = 0;
  int action_dim_ = 0;
  DynamicsSpec spec_;
  RegressionNetwork network_;
  densities::DiagonalGaussian noise_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_DYNAMICS_MODEL_H_
