// hpn/inference/habit_factor.h: the habit factor of docs/method.md §2.
//
//   l_hab(z, a; k) = log N(a; g_k(z, u), S_k)
//   raw residual     r = a - g_k(z, u)
//   whitened         w = S_k^{-1/2} r                (S_k: operator k's noise model)
//   l_hab            = -|w|^2 / 2 + log_normalizer()
//
// As the physics factor (physics_factor.h), one residual in two modes: HabitFactor for
// one candidate's command u (Ceres and Ipopt, MakeCostFunction in factors.h), and
// BatchedHabitFactor<Scalar> for a column block of candidates (the reverse scorer). The
// command is data, not a variable. operator_id may be kAnyOperator for the pooled prior of
// a pooled habits model. The constant is kept: operators' S_k differ, and operator
// identification compares them.
//
//   hpn::inference::HabitFactor hab(habits, /*operator_id=*/3, command);
//   double l = hpn::inference::LogLikelihood(hab, state.data(), action.data());
#ifndef HPN_INFERENCE_HABIT_FACTOR_H_
#define HPN_INFERENCE_HABIT_FACTOR_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hpn/inference/gaussian_factor.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

class HabitFactor : public GaussianFactor<HabitFactor> {
 public:
  // Throws std::invalid_argument on sizes that disagree with the habits or an operator
  // they do not know, std::domain_error on a non-finite command.
  HabitFactor(HabitsView habits, int operator_id, Eigen::VectorXd command)
      : GaussianFactor(habits.noise(operator_id)), habits_(habits), operator_id_(operator_id), command_(std::move(command)) {
    constexpr const char* kFunction = "HabitFactor";
    hpn::internal::CheckSizeMatch(kFunction, "command", command_.size(), "command_dim()", habits.command_dim());
    hpn::internal::CheckSizeMatch(kFunction, "the noise model's dim()", num_residuals(), "action_dim()",
                                  habits.action_dim());
    hpn::internal::CheckAllFinite(kFunction, "command", command_);
  }

  int state_dim() const { return habits_.state_dim(); }
  int action_dim() const { return habits_.action_dim(); }
  int operator_id() const { return operator_id_; }
  const Eigen::VectorXd& command() const { return command_; }

  // r = action - g_k(state, command).
  template <typename T>
  bool Residual(const T* state, const T* action, T* residual) const {
    std::vector<T> command(command_.size());
    for (int i = 0; i < command_.size(); ++i) command[i] = T(command_[i]);
    habits_.Predict(operator_id_, state, command.data(), residual);
    for (int i = 0; i < num_residuals(); ++i) residual[i] = action[i] - residual[i];
    return true;
  }
 private:
  HabitsView habits_;
  int operator_id_;
  Eigen::VectorXd command_;
};

// Operator k's habit factor for a column block of candidates, each with its own command:
// l_hab of every column. Holds its own buffers: each thread copies the factor.
template <typename Scalar>
class BatchedHabitFactor : public BatchedGaussianFactor<Scalar> {
 public:
  using Matrix = typename BatchedGaussianFactor<Scalar>::Matrix;

  BatchedHabitFactor(HabitsView habits, int operator_id)
      : BatchedGaussianFactor<Scalar>(habits.MakeBlockPredictor<Scalar>(operator_id), habits.noise(operator_id)) {}

  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_likelihood) {
    this->residual_ = actions - this->predictor_->Predict(states, commands);  // r = a - g_k(z, u)
    log_likelihood = this->noise_.LogDensityBlock(this->residual_);
  }
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_HABIT_FACTOR_H_
