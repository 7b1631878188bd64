#include "hpn/models/habits/gaussian_habits.h"

namespace hpn::models {

GaussianHabits::GaussianHabits(int state_dim, int command_dim, int action_dim, int num_operators,
                               const HabitSpec& spec, std::mt19937_64& rng)
    : HabitLayout(state_dim, command_dim, action_dim, num_operators, spec) {
  RequireDensity("GaussianHabits", spec, HabitDensity::kGaussian);
  for (int i = 0; i < num_networks(); ++i) networks_.emplace_back(NetworkSpec(action_dim), 0, rng);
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
