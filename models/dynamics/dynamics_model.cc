#include "hpn/models/dynamics/dynamics_model.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

DynamicsModel::DynamicsModel(int state_dim, int action_dim, const DynamicsSpec& spec,
                             std::mt19937_64& rng)
    : state_dim_(state_dim), action_dim_(action_dim), spec_(spec) {
  hpn::internal::CheckPositive("DynamicsModel", "state_dim", state_dim);
  hpn::internal::CheckPositive("DynamicsModel", "action_dim", action_dim);
  MlpSpec mlp{{state_dim + action_dim}, spec.activation};
  if (spec.kind != DynamicsKind::kLinear) {
    mlp.widths.insert(mlp.widths.end(), spec.hidden.begin(), spec.hidden.end());
  } else {
    spec_.hidden.clear();
  }
  mlp.widths.push_back(state_dim);
  network_ = RegressionNetwork(mlp, spec.kind == DynamicsKind::kResidual ? state_dim : 0, rng);
  noise_ = densities::DiagonalGaussian(Eigen::VectorXd::Ones(state_dim));
}

void DynamicsModel::set_noise(densities::DiagonalGaussian noise) {
  hpn::internal::CheckSizeMatch("DynamicsModel::set_noise", "noise.dim()", noise.dim(),
                                "state_dim()", state_dim_);
  noise_ = std::move(noise);
}

Eigen::MatrixXd DynamicsModel::Inputs(const Eigen::MatrixXd& states,
                                      const Eigen::MatrixXd& actions) {
  hpn::internal::CheckSizeMatch("DynamicsModel::Inputs", "actions.cols()", actions.cols(),
                                "states.cols()", states.cols());
  Eigen::MatrixXd x(states.rows() + actions.rows(), states.cols());
  x << states, actions;
  return x;
}

Eigen::MatrixXd DynamicsModel::PredictBatch(const Eigen::MatrixXd& states,
                                            const Eigen::MatrixXd& actions) const {
  hpn::internal::CheckSizeMatch("DynamicsModel::PredictBatch", "states.rows()", states.rows(),
                                "state_dim()", state_dim_);
  hpn::internal::CheckSizeMatch("DynamicsModel::PredictBatch", "actions.rows()",
                                actions.rows(), "action_dim()", action_dim_);
  return network_.PredictBatch(Inputs(states, actions));
}

Eigen::VectorXd DynamicsModel::LogLikelihood(const Eigen::MatrixXd& states,
                                             const Eigen::MatrixXd& actions,
                                             const Eigen::MatrixXd& next_states) const {
  constexpr const char* kFunction = "DynamicsModel::LogLikelihood";
  hpn::internal::CheckSizeMatch(kFunction, "next_states.rows()", next_states.rows(),
                                "state_dim()", state_dim_);
  hpn::internal::CheckSizeMatch(kFunction, "next_states.cols()", next_states.cols(),
                                "states.cols()", states.cols());
  hpn::internal::CheckAllFinite(kFunction, "states", states);
  hpn::internal::CheckAllFinite(kFunction, "actions", actions);
  hpn::internal::CheckAllFinite(kFunction, "next_states", next_states);
  return noise_.LogLikelihood(PredictBatch(states, actions) - next_states);
}

double DynamicsModel::MeanSquaredError(const Eigen::MatrixXd& states,
                                       const Eigen::MatrixXd& actions,
                                       const Eigen::MatrixXd& next_states) const {
  hpn::internal::CheckSizeMatch("DynamicsModel::MeanSquaredError", "next_states.cols()",
                                next_states.cols(), "states.cols()", states.cols());
  if (states.cols() == 0) return 0.0;
  return (PredictBatch(states, actions) - next_states).colwise().squaredNorm().mean();
}

}  // namespace hpn::models
