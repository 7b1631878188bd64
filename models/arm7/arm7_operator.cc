#include "hpn/models/arm7/arm7_operator.h"

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "hpn/internal/check.h"
#include "hpn/models/arm7/arm7_task.h"
#include "hpn/rng.h"

namespace hpn::models {

void OperatorHabit::Validate() const {
  constexpr const char* kFunction = "OperatorHabit::Validate";
  internal::CheckPositive(kFunction, "gain", gain);
  internal::CheckInRange(kFunction, "speed_fraction", speed_fraction, 1e-3, 1.0);
  internal::CheckNonNegative(kFunction, "posture_gain", posture_gain);
  internal::CheckNonNegative(kFunction, "overshoot", overshoot);
  style.Validate(kFunction);
}

void HabitVariety::Validate() const {
  internal::CheckInRange("HabitVariety::Validate", "habit_spread", spread, 0.0, 1.0);
  internal::CheckNonNegative("HabitVariety::Validate", "action_noise_scale", action_noise_scale);
}

std::vector<OperatorHabit> SampleOperatorHabits(int num_operators,
                                                const Arm7Dynamics::Parameters& physics,
                                                const HabitVariety& variety, std::mt19937_64& rng) {
  internal::CheckPositive("SampleOperatorHabits", "num_operators", num_operators);
  variety.Validate();
  const int k = num_operators;
  const double s = variety.spread;
  // K values over the middle `spread` of [lo, hi]; spread 1 gives [lo, hi] exactly.
  const auto draw = [&](double lo, double hi) {
    const double margin = 0.5 * (1.0 - s) * (hi - lo);
    return Stratified(k, lo + margin, hi - margin, rng);
  };
  const auto gain = draw(1.5, 5.0);
  const auto speed = draw(0.3, 0.9);
  const auto smoothing = draw(0.0, 0.8);
  const auto posture_gain = draw(0.2, 2.0);
  const auto pause_probability = draw(0.0, 0.04);
  const auto pause_length = draw(3.0, 11.0);
  const auto tremor = draw(0.0, 0.08);
  const auto tremor_frequency = draw(4.0, 9.0);
  const auto overshoot = draw(0.0, 0.35);
  const auto noise = draw(0.005, 0.03);
  std::vector<OperatorHabit> habits(k);
  for (int i = 0; i < k; ++i) {
    OperatorHabit& h = habits[i];
    h.gain = gain[i];
    h.speed_fraction = speed[i];
    h.posture_gain = posture_gain[i];
    h.overshoot = overshoot[i];
    h.style = {.smoothing = smoothing[i],
               .pause_probability = pause_probability[i],
               .pause_length = static_cast<int>(pause_length[i]),
               .tremor_amplitude = tremor[i],
               .tremor_frequency = tremor_frequency[i],
               .action_noise = variety.action_noise_scale * noise[i]};
    for (int j = 0; j < Arm7Dynamics::kStateDim; ++j) {
      h.bias[j] = s * 0.04 * StandardNormal(rng);
      const double mid = 0.5 * (physics.lower[j] + physics.upper[j]);
      const double half = s * 0.25 * (physics.upper[j] - physics.lower[j]);
      h.posture[j] = Uniform(rng, mid - half, mid + half);
    }
  }
  return habits;
}

Arm7Operator::Arm7Operator(const OperatorHabit& habit, const Arm7Dynamics::Parameters& physics)
    : habit_(habit), physics_(physics), task_map_(Arm7TaskMap()), style_(habit.style, Arm7Dynamics::kActionDim) {
  habit_.Validate();
  task_map_pinv_ = task_map_.completeOrthogonalDecomposition().pseudoInverse();
  null_projector_ = Eigen::MatrixXd::Identity(Arm7Dynamics::kStateDim, Arm7Dynamics::kStateDim) -
                    task_map_pinv_ * task_map_;
}

Eigen::VectorXd Arm7Operator::Act(const Eigen::VectorXd& state, const Eigen::VectorXd& goal,
                                  const Eigen::VectorXd& segment_start, double progress,
                                  double time, std::mt19937_64& rng) {
  const Eigen::VectorXd aim =
      progress < 0.6 ? Eigen::VectorXd(goal + habit_.overshoot * (goal - segment_start)) : goal;
  Eigen::VectorXd posture(Arm7Dynamics::kStateDim);
  for (int j = 0; j < Arm7Dynamics::kStateDim; ++j) posture[j] = habit_.posture[j];
  Eigen::VectorXd action = task_map_pinv_ * (habit_.gain * (aim - task_map_ * state)) +
                           habit_.posture_gain * (null_projector_ * (posture - state));

  // Speed preference: scale the whole action so its fastest joint keeps to the cap.
  double excess = 0.0;
  for (int j = 0; j < Arm7Dynamics::kActionDim; ++j) {
    excess = std::max(excess, std::abs(action[j]) /
                                  (habit_.speed_fraction * physics_.velocity_limit[j]));
  }
  if (excess > 1.0) action /= excess;
  for (int j = 0; j < Arm7Dynamics::kActionDim; ++j) action[j] += habit_.bias[j];
  return style_.Apply(action, time, rng);
}

}  // namespace hpn::models
