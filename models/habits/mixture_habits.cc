#include "hpn/models/habits/mixture_habits.h"

#include "hpn/internal/check.h"

namespace hpn::models {

MixtureHabits::MixtureHabits(int state_dim, int command_dim, int action_dim, int num_operators,
                             const HabitSpec& spec, std::mt19937_64& rng)
    : HabitLayout(state_dim, command_dim, action_dim, num_operators, spec) {
  RequireDensity("MixtureHabits", spec, HabitDensity::kMixture);
  const densities::MixtureHead head(spec.components, Eigen::VectorXd::Constant(action_dim, spec.min_sigma));
  for (int i = 0; i < num_networks(); ++i) networks_.emplace_back(NetworkSpec(head.raw_dim()), 0, rng);
  heads_.assign(num_networks(), head);
}

void MixtureHabits::set_mixture_head(int index, densities::MixtureHead head) {
  constexpr const char* kFunction = "MixtureHabits::set_mixture_head";
  hpn::internal::CheckInRange(kFunction, "index", index, 0, num_networks() - 1);
  hpn::internal::CheckSizeMatch(kFunction, "head.components()", head.components(), "spec().components",
                                spec().components);
  hpn::internal::CheckSizeMatch(kFunction, "head.dim()", head.dim(), "action_dim()", action_dim());
  heads_[index] = std::move(head);
}

Eigen::MatrixXd MixtureHabits::RawBatch(int operator_id, const Eigen::MatrixXd& states,
                                        const Eigen::MatrixXd& commands) const {
  return networks_[NetworkIndex(operator_id)].PredictBatch(Inputs(operator_id, states, commands));
}

Eigen::MatrixXd MixtureHabits::PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                                            const Eigen::MatrixXd& commands) const {
  return heads_[NetworkIndex(operator_id)].MeanBlock(RawBatch(operator_id, states, commands));
}

Eigen::VectorXd MixtureHabits::LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                             const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions) const {
  CheckBatch("MixtureHabits::LogLikelihood", states, commands, actions);
  return heads_[NetworkIndex(operator_id)].LogDensityBlock(RawBatch(operator_id, states, commands), actions);
}

}  // namespace hpn::models
