#include "hpn/models/arm7/arm7_dynamics.h"

#include <algorithm>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

void Arm7Dynamics::Parameters::Validate() const {
  constexpr const char* kFunction = "Arm7Dynamics::Parameters::Validate";
  internal::CheckPositive(kFunction, "dt", dt);
  internal::CheckNonNegative(kFunction, "coupling", coupling);
  internal::CheckNonNegative(kFunction, "sag", sag);
  internal::CheckNonNegative(kFunction, "process_noise", process_noise);
  for (int i = 0; i < kStateDim; ++i) {
    const std::string joint = "[" + std::to_string(i) + "]";
    internal::CheckPositive(kFunction, "velocity_limit" + joint, velocity_limit[i]);
    if (!(lower[i] < upper[i])) {
      internal::ThrowDomainError(kFunction, "lower" + joint + " is " +
                                                internal::FormatValue(lower[i]) +
                                                ", but must be below upper" + joint + " (" +
                                                internal::FormatValue(upper[i]) + ").");
    }
  }
}

Arm7Dynamics::Arm7Dynamics(const Parameters& parameters) : p_(parameters) {
  p_.Validate();
}

Eigen::VectorXd Arm7Dynamics::Mean(const Eigen::VectorXd& state,
                                   const Eigen::VectorXd& action) const {
  internal::CheckSizeMatch("Arm7Dynamics::Mean", "state", state.size(), "kStateDim",
                           kStateDim);
  internal::CheckSizeMatch("Arm7Dynamics::Mean", "action", action.size(), "kActionDim",
                           kActionDim);
  Eigen::VectorXd next(kStateDim);
  Mean(state.data(), action.data(), next.data());
  return next;
}

Eigen::VectorXd Arm7Dynamics::Step(const Eigen::VectorXd& state,
                                   const Eigen::VectorXd& action,
                                   std::mt19937_64& rng) const {
  Eigen::VectorXd next = Mean(state, action);
  for (int i = 0; i < kStateDim; ++i) {
    next[i] = std::clamp(next[i] + p_.process_noise * StandardNormal(rng), p_.lower[i],
                         p_.upper[i]);
  }
  return next;
}

}  // namespace hpn::models
