#include "hpn/models/habits/habit_layout.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

HabitLayout::HabitLayout(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec)
    : state_dim_(state_dim),
      command_dim_(command_dim),
      action_dim_(action_dim),
      num_operators_(num_operators),
      spec_(spec) {
  constexpr const char* kFunction = "HabitLayout";
  hpn::internal::CheckPositive(kFunction, "state_dim", state_dim);
  hpn::internal::CheckPositive(kFunction, "command_dim", command_dim);
  hpn::internal::CheckPositive(kFunction, "action_dim", action_dim);
  hpn::internal::CheckPositive(kFunction, "num_operators", num_operators);
  hpn::internal::CheckPositive(kFunction, "components", spec.components);
  hpn::internal::CheckPositive(kFunction, "min_sigma", spec.min_sigma);
  hpn::internal::CheckPositive(kFunction, "flow_tolerance", spec.flow_tolerance);
  noise_.assign(num_operators + (spec.pooled ? 1 : 0), densities::DiagonalGaussian(Eigen::VectorXd::Ones(action_dim)));
}

void HabitLayout::CheckOperator(const char* function, int operator_id) const {
  if (operator_id == kAnyOperator && !pooled()) {
    hpn::internal::ThrowInvalidArgument(
        function, "a per-operator habit model has no pooled prior; train a pooled one (HabitSpec::pooled).");
  }
  if (operator_id != kAnyOperator && (operator_id < 0 || operator_id >= num_operators_)) {
    hpn::internal::ThrowInvalidArgument(function, "operator id " + std::to_string(operator_id) +
                                                      " is unknown to this habit model (it has " +
                                                      std::to_string(num_operators_) + " operators).");
  }
}

void HabitLayout::CheckBatch(const char* function, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                             const Eigen::MatrixXd& actions) const {
  hpn::internal::CheckSizeMatch(function, "states.rows()", states.rows(), "state_dim()", state_dim_);
  hpn::internal::CheckSizeMatch(function, "commands.rows()", commands.rows(), "command_dim()", command_dim_);
  hpn::internal::CheckSizeMatch(function, "commands.cols()", commands.cols(), "states.cols()", states.cols());
  hpn::internal::CheckSizeMatch(function, "actions.rows()", actions.rows(), "action_dim()", action_dim_);
  hpn::internal::CheckSizeMatch(function, "actions.cols()", actions.cols(), "states.cols()", states.cols());
  hpn::internal::CheckAllFinite(function, "states", states);
  hpn::internal::CheckAllFinite(function, "commands", commands);
  hpn::internal::CheckAllFinite(function, "actions", actions);
}

void HabitLayout::RequireDensity(const char* type, const HabitSpec& spec, HabitDensity density) {
  if (spec.density != density) {
    hpn::internal::ThrowInvalidArgument(type, "the spec's density is " + std::string(ToString(spec.density)) +
                                                  ", not " + std::string(ToString(density)) + ".");
  }
}

MlpSpec HabitLayout::NetworkSpec(int output_dim) const {
  MlpSpec mlp{{input_dim()}, spec_.activation};
  mlp.widths.insert(mlp.widths.end(), spec_.hidden.begin(), spec_.hidden.end());
  mlp.widths.push_back(output_dim);
  return mlp;
}

Eigen::MatrixXd HabitLayout::WithCode(const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                      const Eigen::VectorXd& code) {
  hpn::internal::CheckSizeMatch("HabitLayout::WithCode", "commands.cols()", commands.cols(), "states.cols()",
                                states.cols());
  Eigen::MatrixXd x(states.rows() + commands.rows() + code.size(), states.cols());
  x << states, commands, code.replicate(1, states.cols());
  return x;
}

int HabitLayout::NetworkIndex(int operator_id) const {
  CheckOperator("HabitLayout::NetworkIndex", operator_id);
  return pooled() ? 0 : operator_id;
}

const densities::DiagonalGaussian& HabitLayout::noise(int operator_id) const {
  CheckOperator("HabitLayout::noise", operator_id);
  return noise_[operator_id == kAnyOperator ? num_operators_ : operator_id];
}

void HabitLayout::set_noise(int operator_id, densities::DiagonalGaussian noise) {
  CheckOperator("HabitLayout::set_noise", operator_id);
  hpn::internal::CheckSizeMatch("HabitLayout::set_noise", "noise.dim()", noise.dim(), "action_dim()", action_dim_);
  noise_[operator_id == kAnyOperator ? num_operators_ : operator_id] = std::move(noise);
}

Eigen::MatrixXd HabitLayout::Inputs(int operator_id, const Eigen::MatrixXd& states,
                                    const Eigen::MatrixXd& commands) const {
  Eigen::MatrixXd x;
  FillInputs(operator_id, states, commands, &x);
  return x;
}

void HabitLayout::FillInputs(int operator_id, const Eigen::Ref<const Eigen::MatrixXd>& states,
                             const Eigen::Ref<const Eigen::MatrixXd>& commands, Eigen::MatrixXd* x) const {
  constexpr const char* kFunction = "HabitLayout::Inputs";
  CheckOperator(kFunction, operator_id);
  hpn::internal::CheckSizeMatch(kFunction, "states.rows()", states.rows(), "state_dim()", state_dim_);
  hpn::internal::CheckSizeMatch(kFunction, "commands.rows()", commands.rows(), "command_dim()", command_dim_);
  hpn::internal::CheckSizeMatch(kFunction, "commands.cols()", commands.cols(), "states.cols()", states.cols());
  const Eigen::VectorXd code = OperatorCode(operator_id);
  x->resize(state_dim_ + command_dim_ + code.size(), states.cols());
  x->topRows(state_dim_) = states;
  x->middleRows(state_dim_, command_dim_) = commands;
  if (code.size() > 0) x->bottomRows(code.size()) = code.replicate(1, states.cols());
}

Eigen::VectorXd HabitLayout::OperatorCode(int operator_id) const {
  if (!pooled()) return Eigen::VectorXd();
  Eigen::VectorXd code = Eigen::VectorXd::Zero(num_operators_ + 1);
  code[operator_id == kAnyOperator ? num_operators_ : operator_id] = 1.0;
  return code;
}

}  // namespace hpn::models
