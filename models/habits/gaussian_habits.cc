#include "hpn/models/habits/gaussian_habits.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

GaussianHabits::GaussianHabits(int state_dim, int command_dim, int action_dim, int num_operators,
                               const HabitSpec& spec, std::mt19937_64& rng)
    : HabitLayout(state_dim, command_dim, action_dim, num_operators, spec) {
  if (spec.density != HabitDensity::kGaussian) {
    hpn::internal::ThrowInvalidArgument("GaussianHabits", "the spec's density is " + std::string(ToString(spec.density)) + ".");
  }
  MlpSpec mlp{{input_dim()}, spec.activation};
  mlp.widths.insert(mlp.widths.end(), spec.hidden.begin(), spec.hidden.end());
  mlp.widths.push_back(action_dim);
  for (int i = 0; i < num_networks(); ++i) networks_.emplace_back(mlp, 0, rng);
}

Eigen::MatrixXd GaussianHabits::PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                                             const Eigen::MatrixXd& commands) const {
  return networks_[NetworkIndex(operator_id)].PredictBatch(Inputs(operator_id, states, commands));
}

Eigen::VectorXd GaussianHabits::LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                              const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions) const {
  CheckBatch("GaussianHabits::LogLikelihood", states, commands, actions);
  return noise(operator_id).LogLikelihood(PredictBatch(operator_id, states, commands) - actions);
}

}  // namespace hpn::models
