#include "hpn/models/habits/mixture_habits.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

MixtureHabits::MixtureHabits(int state_dim, int command_dim, int action_dim, int num_operators,
                             const HabitSpec& spec, std::mt19937_64& rng)
    : HabitLayout(state_dim, command_dim, action_dim, num_operators, spec) {
  if (spec.density != HabitDensity::kMixture) {
    hpn::internal::ThrowInvalidArgument("MixtureHabits", "the spec's density is " + std::string(ToString(spec.density)) + ".");
  }
  const MixtureHead head(spec.components, Eigen::VectorXd::Constant(action_dim, spec.min_sigma));
  MlpSpec mlp{{input_dim()}, spec.activation};
  mlp.widths.insert(mlp.widths.end(), spec.hidden.begin(), spec.hidden.end());
  mlp.widths.push_back(head.raw_dim());
  for (int i = 0; i < num_networks(); ++i) networks_.emplace_back(mlp, 0, rng);
  heads_.assign(num_networks(), head);
}

void MixtureHabits::set_mixture_head(int index, MixtureHead head) {
  constexpr const char* kFunction = "MixtureHabits::set_mixture_head";
  hpn::internal::CheckInRange(kFunction, "index", index, 0, num_networks() - 1);
  hpn::internal::CheckSizeMatch(kFunction, "head.components()", head.components(), "spec().components",
                                spec().components);
  hpn::internal::CheckSizeMatch(kFunction, "head.dim()", head.dim(), "action_dim()", action_dim());
  heads_[index] = std::move(head);
}

Eigen::MatrixXd MixtureHabits::PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                                            const Eigen::MatrixXd& commands) const {
  const int index = NetworkIndex(operator_id);
  return heads_[index].MeanBlock(networks_[index].PredictBatch(Inputs(operator_id, states, commands)));
}

Eigen::VectorXd MixtureHabits::LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                             const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions) const {
  CheckBatch("MixtureHabits::LogLikelihood", states, commands, actions);
  const int index = NetworkIndex(operator_id);
  return heads_[index].LogDensityBlock(networks_[index].PredictBatch(Inputs(operator_id, states, commands)), actions);
}

}  // namespace hpn::models
