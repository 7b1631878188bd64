#include "hpn/models/habits/habit_model.h"

namespace hpn::models {

namespace {

HabitModel::Alternatives MakeDensity(int state_dim, int command_dim, int action_dim, int num_operators,
                                     const HabitSpec& spec, std::mt19937_64& rng) {
  switch (spec.density) {
    case HabitDensity::kMixture:
      return MixtureHabits(state_dim, command_dim, action_dim, num_operators, spec, rng);
    case HabitDensity::kFlow:
      return FlowHabits(state_dim, command_dim, action_dim, num_operators, spec, rng);
    case HabitDensity::kGaussian:
      break;
  }
  return GaussianHabits(state_dim, command_dim, action_dim, num_operators, spec, rng);
}

}  // namespace

HabitModel::HabitModel(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec,
                       std::mt19937_64& rng)
    : habits_(MakeDensity(state_dim, command_dim, action_dim, num_operators, spec, rng)) {}

}  // namespace hpn::models
