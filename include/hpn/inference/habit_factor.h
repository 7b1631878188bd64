// hpn/inference/habit_factor.h: the habit factor of docs/method.md §2.
//
//   l_hab(z, a; k) = log p(a | z, u, k)
//
// Gaussian habits (a ~ N(g_k(z, u), S_k)) are read through their whitened residual, as
// every other factor:
//   raw residual     r = a - g_k(z, u)
//   whitened         w = S_k^{-1/2} r                (S_k: operator k's noise model)
//   l_hab            = -|w|^2 / 2 + log_normalizer()
// Any other density (the mixture habits) has no residual, so the factor gives a least
// squares solver one that yields the same objective (log_density_residual.h):
//   w = sqrt(2 (c - l_hab)),   c = LogDensityBound(k) + 1 > l_hab everywhere
//   l_hab            = -|w|^2 / 2 + c                 (log_normalizer() is c)
// so Ceres' 1/2 |w|^2 is -l_hab up to a constant in both cases.
//
// As the physics factor (physics_factor.h), one factor in two modes: HabitFactor for one
// candidate's command u (Ceres and Ipopt, MakeCostFunction in factors.h), and
// BatchedHabitFactor<Scalar> for a column block of candidates (the reverse scorer). The
// command is data, not a variable. operator_id may be kAnyOperator for the pooled prior of
// a pooled habits model. The constant is kept: operators' densities differ in spread, and
// operator identification compares them.
//
//   hpn::inference::HabitFactor hab(habits, /*operator_id=*/3, command);
//   double l = hpn::inference::LogLikelihood(hab, state.data(), action.data());
#ifndef HPN_INFERENCE_HABIT_FACTOR_H_
#define HPN_INFERENCE_HABIT_FACTOR_H_

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/block_log_density.h"
#include "hpn/inference/log_density_residual.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

class HabitFactor {
 public:
  // Throws std::invalid_argument on sizes that disagree with the habits or an operator
  // they do not know, std::domain_error on a non-finite command.
  HabitFactor(HabitsView habits, int operator_id, Eigen::VectorXd command)
      : habits_(habits),
        operator_id_(operator_id),
        command_(std::move(command)),
        gaussian_(habits.is_gaussian()),
        noise_(habits.noise(operator_id)),
        bound_(gaussian_ ? noise_.log_normalizer() : LogDensityConstant(habits.LogDensityBound(operator_id))) {
    constexpr const char* kFunction = "HabitFactor";
    if (!habits.has_derivatives() || !std::isfinite(bound_)) {
      hpn::internal::ThrowInvalidArgument(
          kFunction, "this habit's density has no least-squares form: it needs derivatives (ceres::Jet members) and "
                     "an upper bound, which a flow's has not; MAP and feasible pasts need a gaussian or mixture habit.");
    }
    hpn::internal::CheckSizeMatch(kFunction, "command", command_.size(), "command_dim()", habits.command_dim());
    hpn::internal::CheckSizeMatch(kFunction, "the noise model's dim()", noise_.dim(), "action_dim()",
                                  habits.action_dim());
    hpn::internal::CheckAllFinite(kFunction, "command", command_);
  }

  int state_dim() const { return habits_.state_dim(); }
  int action_dim() const { return habits_.action_dim(); }
  int operator_id() const { return operator_id_; }
  const Eigen::VectorXd& command() const { return command_; }
  bool is_gaussian() const { return gaussian_; }
  // action_dim() whitened residuals for a Gaussian habit, one otherwise.
  int num_residuals() const { return gaussian_ ? noise_.dim() : 1; }
  // The constant c with l_hab = -|w|^2 / 2 + c.
  double log_normalizer() const { return bound_; }

  // w at (state, action); false where it is undefined (Ceres then steps back).
  template <typename T>
  bool operator()(const T* state, const T* action, T* whitened) const {
    std::vector<T> command(command_.size());
    for (int i = 0; i < command_.size(); ++i) command[i] = T(command_[i]);
    if (!gaussian_) return LogDensityResidual(habits_.LogDensity(operator_id_, state, command.data(), action), bound_, whitened);
    habits_.Predict(operator_id_, state, command.data(), whitened);
    for (int i = 0; i < noise_.dim(); ++i) whitened[i] = action[i] - whitened[i];  // r = a - g_k(z, u)
    noise_.Whiten(whitened, whitened);
    return true;
  }

 private:
  HabitsView habits_;
  int operator_id_;
  Eigen::VectorXd command_;
  bool gaussian_;
  densities::DiagonalGaussian noise_;
  double bound_;
};

// Operator k's habit factor for a column block of candidates, each with its own command:
// l_hab of every column. Holds its own buffers: each thread copies the factor.
template <typename Scalar>
class BatchedHabitFactor {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  BatchedHabitFactor(HabitsView habits, int operator_id)
      : density_(habits.MakeBlockLogDensity<Scalar>(operator_id)) {}
  BatchedHabitFactor(const BatchedHabitFactor& other) : density_(other.density_->Clone()) {}
  BatchedHabitFactor& operator=(const BatchedHabitFactor&) = delete;

  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_likelihood) {
    density_->Evaluate(states, commands, actions, log_likelihood);
  }

 private:
  std::unique_ptr<densities::BlockLogDensity<Scalar>> density_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_HABIT_FACTOR_H_
