// hpn/inference/factors.h: the physics and habit factors of PROTOCOL §2, as whitened
// residuals that the scorer and the Ceres problems share.
//
//   l_phys(z, a) = log N(z'; f(z, a), diag(sigma_f^2))      r = (f(z, a) - z') / sigma_f
//   l_hab(z, a)  = log N(a; g_k(z, u), diag(sigma_k^2))     r = (a - g_k(z, u)) / sigma_k
//   l            = -|r|^2 / 2 + log_normalizer()
//
// A factor is a small copyable functor, operator()(state, action, residual) templated on
// T (double or ceres::Jet), so MakeCostFunction hands the very same residual to Ceres and
// the MAP past cannot disagree with the posterior about the model. The dynamics and habit
// are any types with these shapes (hpn's DynamicsModel and HabitModel have them, and so
// can a user's own model). A PhysicsFactor keeps a pointer to its dynamics, which must
// outlive it; a HabitFactor copies its habit, which is meant to be a small view of one
// operator (like OperatorHabit) over a model that outlives the factor:
//
//   struct MyDynamics {
//     int state_dim() const; int action_dim() const;
//     template <typename T> void Predict(const T* state, const T* action, T* next) const;
//   };
//   struct MyHabit {   // one operator's habit
//     int state_dim() const; int command_dim() const; int action_dim() const;
//     template <typename T> void Predict(const T* state, const T* command, T* action) const;
//   };
//
//   hpn::inference::PhysicsFactor<MyDynamics> phys(f, next_state, sigma);
//   double l = hpn::inference::LogLikelihood(phys, state.data(), action.data());
#ifndef HPN_INFERENCE_FACTORS_H_
#define HPN_INFERENCE_FACTORS_H_

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hpn/internal/check.h"
#include "hpn/models/dynamics_model.h"
#include "hpn/models/habit_model.h"

namespace hpn::inference {

namespace internal {

// -d/2 log(2 pi) - sum log sigma_i; throws std::domain_error for sigma <= 0 or non-finite.
inline double GaussianLogNormalizer(const char* function, const Eigen::VectorXd& sigma) {
  for (int i = 0; i < sigma.size(); ++i) {
    if (!(sigma[i] > 0.0) || !std::isfinite(sigma[i])) {
      hpn::internal::ThrowDomainError(function, "sigma[" + std::to_string(i) + "] is " +
                                                    hpn::internal::FormatValue(sigma[i]) +
                                                    ", but must be positive.");
    }
  }
  return -0.5 * sigma.size() * std::log(2.0 * std::numbers::pi) - sigma.array().log().sum();
}

}  // namespace internal

template <typename Dynamics>
class PhysicsFactor {
 public:
  // Throws std::invalid_argument on sizes that disagree with f, std::domain_error on a
  // non-finite next_state or sigma <= 0.
  PhysicsFactor(const Dynamics& dynamics, Eigen::VectorXd next_state, Eigen::VectorXd sigma)
      : dynamics_(&dynamics), next_state_(std::move(next_state)), sigma_(std::move(sigma)) {
    constexpr const char* kFunction = "PhysicsFactor";
    hpn::internal::CheckSizeMatch(kFunction, "next_state", next_state_.size(), "state_dim()",
                                  dynamics.state_dim());
    hpn::internal::CheckSizeMatch(kFunction, "sigma", sigma_.size(), "state_dim()",
                                  dynamics.state_dim());
    hpn::internal::CheckAllFinite(kFunction, "next_state", next_state_);
    log_normalizer_ = internal::GaussianLogNormalizer(kFunction, sigma_);
  }

  int num_residuals() const { return static_cast<int>(next_state_.size()); }
  int state_dim() const { return dynamics_->state_dim(); }
  int action_dim() const { return dynamics_->action_dim(); }
  double log_normalizer() const { return log_normalizer_; }

  template <typename T>
  bool operator()(const T* state, const T* action, T* residual) const {
    dynamics_->Predict(state, action, residual);
    for (int i = 0; i < num_residuals(); ++i) {
      residual[i] = (residual[i] - next_state_[i]) / sigma_[i];
    }
    return true;
  }

 private:
  const Dynamics* dynamics_;
  Eigen::VectorXd next_state_;
  Eigen::VectorXd sigma_;
  double log_normalizer_ = 0.0;
};

template <typename Habit>
class HabitFactor {
 public:
  HabitFactor(const Habit& habit, Eigen::VectorXd command, Eigen::VectorXd sigma)
      : habit_(habit), command_(std::move(command)), sigma_(std::move(sigma)) {
    constexpr const char* kFunction = "HabitFactor";
    hpn::internal::CheckSizeMatch(kFunction, "command", command_.size(), "command_dim()",
                                  habit.command_dim());
    hpn::internal::CheckSizeMatch(kFunction, "sigma", sigma_.size(), "action_dim()",
                                  habit.action_dim());
    hpn::internal::CheckAllFinite(kFunction, "command", command_);
    log_normalizer_ = internal::GaussianLogNormalizer(kFunction, sigma_);
  }

  int num_residuals() const { return static_cast<int>(sigma_.size()); }
  int state_dim() const { return habit_.state_dim(); }
  int action_dim() const { return habit_.action_dim(); }
  double log_normalizer() const { return log_normalizer_; }

  template <typename T>
  bool operator()(const T* state, const T* action, T* residual) const {
    std::vector<T> command(command_.size());
    for (int i = 0; i < command_.size(); ++i) command[i] = T(command_[i]);
    habit_.Predict(state, command.data(), residual);
    for (int i = 0; i < num_residuals(); ++i) {
      residual[i] = (action[i] - residual[i]) / sigma_[i];
    }
    return true;
  }

 private:
  Habit habit_;  // a copy: habits are small views (OperatorHabit), unlike dynamics
  Eigen::VectorXd command_;
  Eigen::VectorXd sigma_;
  double log_normalizer_ = 0.0;
};

// One operator's habit out of a HabitModel (kAnyOperator for the pooled prior).
class OperatorHabit {
 public:
  OperatorHabit(const models::HabitModel& model, int operator_id)
      : model_(&model), operator_id_(operator_id) {
    model.NetworkIndex(operator_id);  // throws for an unknown operator
  }
  int state_dim() const { return model_->state_dim(); }
  int command_dim() const { return model_->command_dim(); }
  int action_dim() const { return model_->action_dim(); }
  const Eigen::VectorXd& sigma() const { return model_->noise(operator_id_).sigma(); }
  template <typename T>
  void Predict(const T* state, const T* command, T* action) const {
    model_->Predict(operator_id_, state, command, action);
  }

 private:
  const models::HabitModel* model_;
  int operator_id_;
};

// l = -|r|^2 / 2 + log_normalizer() at (state, action); -inf where the factor is undefined.
template <typename Factor>
double LogLikelihood(const Factor& factor, const double* state, const double* action) {
  std::vector<double> r(factor.num_residuals());
  if (!factor(state, action, r.data())) return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (double v : r) sum += v * v;
  return -0.5 * sum + factor.log_normalizer();
}

// Ceres autodiff over the two parameter blocks (state, action) of a factor. Ceres owns
// the returned function once it is added to a Problem.
template <typename Factor, int kStateDim, int kActionDim>
std::unique_ptr<ceres::CostFunction> MakeCostFunction(const Factor& factor) {
  hpn::internal::CheckSizeMatch("MakeCostFunction", "kStateDim", kStateDim, "state_dim()",
                                factor.state_dim());
  hpn::internal::CheckSizeMatch("MakeCostFunction", "kActionDim", kActionDim, "action_dim()",
                                factor.action_dim());
  return std::make_unique<ceres::AutoDiffCostFunction<Factor, ceres::DYNAMIC, kStateDim, kActionDim>>(
      new Factor(factor), factor.num_residuals());
}

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_FACTORS_H_
