#include "hpn/models/habits/operator_style.h"

#include <cmath>
#include <numbers>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

void OperatorStyle::Validate(const char* function) const {
  internal::CheckInRange(function, "smoothing", smoothing, 0.0, 0.99);
  internal::CheckInRange(function, "pause_probability", pause_probability, 0.0, 1.0);
  internal::CheckNonNegative(function, "pause_length", pause_length);
  internal::CheckNonNegative(function, "tremor_amplitude", tremor_amplitude);
  internal::CheckNonNegative(function, "tremor_frequency", tremor_frequency);
  internal::CheckNonNegative(function, "action_noise", action_noise);
}

void OperatorStyle::AddToJson(nlohmann::json& habit) const {
  habit["smoothing"] = smoothing;
  habit["pause_probability"] = pause_probability;
  habit["pause_length"] = pause_length;
  habit["tremor_amplitude"] = tremor_amplitude;
  habit["tremor_frequency"] = tremor_frequency;
  habit["action_noise"] = action_noise;
}

ActionPipeline::ActionPipeline(const OperatorStyle& style, int action_dim)
    : style_(style), previous_action_(Eigen::VectorXd::Zero(action_dim)) {
  style_.Validate("ActionPipeline");
}

Eigen::VectorXd ActionPipeline::Apply(const Eigen::VectorXd& a0, double time, std::mt19937_64& rng) {
  internal::CheckSizeMatch("ActionPipeline::Apply", "a0", a0.size(), "the action", previous_action_.size());
  Eigen::VectorXd action = style_.smoothing * previous_action_ + (1.0 - style_.smoothing) * a0;
  if (pause_remaining_ > 0) {
    --pause_remaining_;
    action.setZero();
  } else if (Uniform01(rng) < style_.pause_probability) {
    pause_remaining_ = style_.pause_length;
  }
  previous_action_ = action;
  for (int j = 0; j < action.size(); ++j) {
    action[j] += style_.tremor_amplitude * std::sin(2.0 * std::numbers::pi * style_.tremor_frequency * time + 0.9 * j) +
                 style_.action_noise * StandardNormal(rng);
  }
  return action;
}

}  // namespace hpn::models
