#include "hpn/models/habits/flow_habits.h"

#include <stdexcept>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/models/flows/flow_sampling.h"

namespace hpn::models {

namespace {

// What one operator's flow needs to be evaluated, copied out of the model (a block
// density may outlive it): the flow, the operator code its condition ends with, and the
// tolerance.
struct OperatorFlow {
  FlowModel flow;
  Eigen::VectorXd code;
  double tolerance = 0.0;

  Eigen::MatrixXd Conditions(const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    return HabitLayout::WithCode(states, commands, code);
  }
  ode::OdeOptions Ode() const { return {ode::OdeMethod::kAdams, tolerance, tolerance}; }
};

OperatorFlow FlowOf(const FlowHabits& habits, int operator_id) {
  return {habits.flow(habits.NetworkIndex(operator_id)), habits.OperatorCode(operator_id),
          habits.spec().flow_tolerance};
}

void ThrowIfFailed(const ode::OdeSummary& summary) {
  if (!summary.success) {
    throw std::runtime_error("a flow habit's solve failed (" + summary.message +
                             "); loosen the model's flow_tolerance (train it again with a larger one).");
  }
}

Eigen::VectorXd LogLikelihoodOf(const OperatorFlow& f, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) {
  FlowDensityOptions options;
  options.ode = f.Ode();
  Eigen::VectorXd log_p;
  ThrowIfFailed(FlowLogDensity(f.flow, actions, f.Conditions(states, commands), options, &log_p));
  return log_p;
}

template <typename Scalar>
class FlowBlockLogDensity final : public densities::BlockLogDensity<Scalar> {
 public:
  using Matrix = typename densities::BlockLogDensity<Scalar>::Matrix;
  explicit FlowBlockLogDensity(OperatorFlow flow) : flow_(std::move(flow)) {}
  std::unique_ptr<densities::BlockLogDensity<Scalar>> Clone() const override {
    return std::make_unique<FlowBlockLogDensity>(flow_);
  }
  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_density) override {
    log_density = LogLikelihoodOf(flow_, states.template cast<double>(), commands.template cast<double>(),
                                  actions.template cast<double>());
  }

 private:
  OperatorFlow flow_;
};

Eigen::MatrixXd Column(const double* x, int rows) { return Eigen::Map<const Eigen::MatrixXd>(x, rows, 1); }

}  // namespace

FlowHabits::FlowHabits(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec,
                       std::mt19937_64& rng)
    : HabitLayout(state_dim, command_dim, action_dim, num_operators, spec) {
  RequireDensity("FlowHabits", spec, HabitDensity::kFlow);
  const VelocityFieldSpec field{action_dim, input_dim(), spec.hidden, spec.activation};
  for (int i = 0; i < num_networks(); ++i) flows_.push_back(MakeFlowModel(field, ToyDistribution::kStandardNormal, rng));
}

void FlowHabits::Predict(int operator_id, const double* state, const double* command, double* action) const {
  Eigen::Map<Eigen::MatrixXd>(action, action_dim(), 1) =
      PredictBatch(operator_id, Column(state, state_dim()), Column(command, command_dim()));
}

Eigen::MatrixXd FlowHabits::PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                                         const Eigen::MatrixXd& commands) const {
  const OperatorFlow f = FlowOf(*this, operator_id);
  Eigen::MatrixXd actions;
  ThrowIfFailed(SampleFlow(f.flow, Eigen::MatrixXd::Zero(action_dim(), states.cols()), f.Conditions(states, commands),
                           f.Ode(), &actions));
  return actions;
}

double FlowHabits::LogDensity(int operator_id, const double* state, const double* command,
                              const double* action) const {
  return LogLikelihood(operator_id, Column(state, state_dim()), Column(command, command_dim()),
                       Column(action, action_dim()))[0];
}

template <typename Scalar>
std::unique_ptr<densities::BlockLogDensity<Scalar>> FlowHabits::MakeBlockLogDensity(int operator_id) const {
  return std::make_unique<FlowBlockLogDensity<Scalar>>(FlowOf(*this, operator_id));
}
template std::unique_ptr<densities::BlockLogDensity<float>> FlowHabits::MakeBlockLogDensity<float>(int) const;
template std::unique_ptr<densities::BlockLogDensity<double>> FlowHabits::MakeBlockLogDensity<double>(int) const;

Eigen::VectorXd FlowHabits::LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                          const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions) const {
  CheckBatch("FlowHabits::LogLikelihood", states, commands, actions);
  return LogLikelihoodOf(FlowOf(*this, operator_id), states, commands, actions);
}

}  // namespace hpn::models
