#include "hpn/models/habit_model.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

HabitModel::HabitModel(int state_dim, int command_dim, int action_dim, int num_operators,
                       const HabitSpec& spec, std::mt19937_64& rng)
    : state_dim_(state_dim),
      command_dim_(command_dim),
      action_dim_(action_dim),
      num_operators_(num_operators),
      spec_(spec) {
  constexpr const char* kFunction = "HabitModel";
  hpn::internal::CheckPositive(kFunction, "state_dim", state_dim);
  hpn::internal::CheckPositive(kFunction, "command_dim", command_dim);
  hpn::internal::CheckPositive(kFunction, "action_dim", action_dim);
  hpn::internal::CheckPositive(kFunction, "num_operators", num_operators);
  hpn::internal::CheckPositive(kFunction, "components", spec.components);
  hpn::internal::CheckPositive(kFunction, "min_sigma", spec.min_sigma);
  // Until training sets the floors in the actions' units (set_mixture_head), unit scales.
  const MixtureHead head(spec.components, Eigen::VectorXd::Constant(action_dim, spec.min_sigma));
  MlpSpec mlp{{input_dim()}, spec.activation};
  mlp.widths.insert(mlp.widths.end(), spec.hidden.begin(), spec.hidden.end());
  mlp.widths.push_back(is_mixture() ? head.raw_dim() : action_dim);
  const int count = spec.pooled ? 1 : num_operators;
  if (is_flow()) {
    hpn::internal::CheckPositive(kFunction, "flow_tolerance", spec.flow_tolerance);
    const VelocityFieldSpec field{action_dim, input_dim(), spec.hidden, spec.activation};
    for (int k = 0; k < count; ++k) flows_.push_back(MakeFlowModel(field, ToyDistribution::kStandardNormal, rng));
  } else {
    for (int k = 0; k < count; ++k) networks_.emplace_back(mlp, 0, rng);
  }
  if (is_mixture()) heads_.assign(count, head);
  noise_.assign(num_operators + (spec.pooled ? 1 : 0),
                DiagonalGaussian(Eigen::VectorXd::Ones(action_dim)));
}

void HabitModel::CheckOperator(const char* function, int operator_id) const {
  if (operator_id == kAnyOperator && !pooled()) {
    hpn::internal::ThrowInvalidArgument(
        function, "a per-operator habit model has no pooled prior; train a pooled one (HabitSpec::pooled).");
  }
  if (operator_id != kAnyOperator && (operator_id < 0 || operator_id >= num_operators_)) {
    hpn::internal::ThrowInvalidArgument(function, "operator id " + std::to_string(operator_id) +
                                                      " is unknown to this habit model (it has " +
                                                      std::to_string(num_operators_) +
                                                      " operators).");
  }
}

int HabitModel::NetworkIndex(int operator_id) const {
  CheckOperator("HabitModel::NetworkIndex", operator_id);
  return pooled() ? 0 : operator_id;
}

void HabitModel::set_mixture_head(int index, MixtureHead head) {
  constexpr const char* kFunction = "HabitModel::set_mixture_head";
  if (!is_mixture()) hpn::internal::ThrowInvalidArgument(kFunction, "only a mixture habit model has a mixture head.");
  hpn::internal::CheckInRange(kFunction, "index", index, 0, num_networks() - 1);
  hpn::internal::CheckSizeMatch(kFunction, "head.components()", head.components(), "spec().components",
                                spec_.components);
  hpn::internal::CheckSizeMatch(kFunction, "head.dim()", head.dim(), "action_dim()", action_dim_);
  heads_[index] = std::move(head);
}

void HabitModel::RefuseFlow(const char* function) const {
  if (!is_flow()) return;
  throw std::logic_error(std::string(function) +
                         ": a flow habit's density and prediction are solved with CVODES in hpn::inference; evaluate "
                         "the model through an hpn::inference::HabitsView (the scorer and operator identification do).");
}

double HabitModel::LogDensityBound(int operator_id) const {
  if (is_flow()) return std::numeric_limits<double>::infinity();
  return is_gaussian() ? noise(operator_id).log_normalizer() : heads_[NetworkIndex(operator_id)].LogDensityBound();
}

const DiagonalGaussian& HabitModel::noise(int operator_id) const {
  CheckOperator("HabitModel::noise", operator_id);
  return noise_[operator_id == kAnyOperator ? num_operators_ : operator_id];
}

void HabitModel::set_noise(int operator_id, DiagonalGaussian noise) {
  CheckOperator("HabitModel::set_noise", operator_id);
  hpn::internal::CheckSizeMatch("HabitModel::set_noise", "noise.dim()", noise.dim(),
                                "action_dim()", action_dim_);
  noise_[operator_id == kAnyOperator ? num_operators_ : operator_id] = std::move(noise);
}

Eigen::MatrixXd HabitModel::Inputs(int operator_id, const Eigen::MatrixXd& states,
                                   const Eigen::MatrixXd& commands) const {
  Eigen::MatrixXd x;
  FillInputs(operator_id, states, commands, &x);
  return x;
}

void HabitModel::FillInputs(int operator_id, const Eigen::Ref<const Eigen::MatrixXd>& states,
                            const Eigen::Ref<const Eigen::MatrixXd>& commands,
                            Eigen::MatrixXd* x) const {
  constexpr const char* kFunction = "HabitModel::Inputs";
  CheckOperator(kFunction, operator_id);
  hpn::internal::CheckSizeMatch(kFunction, "states.rows()", states.rows(), "state_dim()",
                                state_dim_);
  hpn::internal::CheckSizeMatch(kFunction, "commands.rows()", commands.rows(),
                                "command_dim()", command_dim_);
  hpn::internal::CheckSizeMatch(kFunction, "commands.cols()", commands.cols(),
                                "states.cols()", states.cols());
  const Eigen::VectorXd code = OperatorCode(operator_id);
  x->resize(state_dim_ + command_dim_ + code.size(), states.cols());
  x->topRows(state_dim_) = states;
  x->middleRows(state_dim_, command_dim_) = commands;
  if (code.size() > 0) x->bottomRows(code.size()) = code.replicate(1, states.cols());
}

Eigen::VectorXd HabitModel::OperatorCode(int operator_id) const {
  if (!pooled()) return Eigen::VectorXd();
  Eigen::VectorXd code = Eigen::VectorXd::Zero(num_operators_ + 1);
  code[operator_id == kAnyOperator ? num_operators_ : operator_id] = 1.0;
  return code;
}

Eigen::MatrixXd HabitModel::PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                                         const Eigen::MatrixXd& commands) const {
  RefuseFlow("HabitModel::PredictBatch");
  const int index = NetworkIndex(operator_id);
  const Eigen::MatrixXd y = networks_[index].PredictBatch(Inputs(operator_id, states, commands));
  return is_gaussian() ? y : heads_[index].MeanBlock(y);
}

Eigen::VectorXd HabitModel::LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                          const Eigen::MatrixXd& commands,
                                          const Eigen::MatrixXd& actions) const {
  constexpr const char* kFunction = "HabitModel::LogLikelihood";
  hpn::internal::CheckSizeMatch(kFunction, "actions.rows()", actions.rows(), "action_dim()",
                                action_dim_);
  hpn::internal::CheckAllFinite(kFunction, "states", states);
  hpn::internal::CheckAllFinite(kFunction, "commands", commands);
  hpn::internal::CheckAllFinite(kFunction, "actions", actions);
  RefuseFlow(kFunction);
  if (is_gaussian()) return noise(operator_id).LogLikelihood(PredictBatch(operator_id, states, commands) - actions);
  const int index = NetworkIndex(operator_id);
  return heads_[index].LogDensityBlock(networks_[index].PredictBatch(Inputs(operator_id, states, commands)), actions);
}

}  // namespace hpn::models
