#include "hpn/inference/flow_habits.h"

#include <stdexcept>
#include <string>

#include "hpn/inference/flow_sampling.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

// What one operator's flow needs to be evaluated, copied out of the model (a block
// density may outlive it): the flow, the operator code its condition ends with, and the
// tolerance.
struct OperatorFlow {
  models::FlowModel flow;
  Eigen::VectorXd code;
  double tolerance = 0.0;

  Eigen::MatrixXd Conditions(const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    hpn::internal::CheckSizeMatch("FlowHabit", "commands.cols()", commands.cols(), "states.cols()", states.cols());
    Eigen::MatrixXd c(states.rows() + commands.rows() + code.size(), states.cols());
    c << states, commands, code.replicate(1, states.cols());
    return c;
  }
  OdeOptions Ode() const { return {OdeMethod::kAdams, tolerance, tolerance}; }
};

OperatorFlow FlowOf(const char* function, const models::HabitModel& habits, int operator_id) {
  if (!habits.is_flow()) hpn::internal::ThrowInvalidArgument(function, "the habit model is not a flow model.");
  return {habits.flow(habits.NetworkIndex(operator_id)), habits.OperatorCode(operator_id),
          habits.spec().flow_tolerance};
}

void ThrowIfFailed(const OdeSummary& summary) {
  if (!summary.success) {
    throw std::runtime_error("a flow habit's solve failed (" + summary.message +
                             "); loosen the model's flow_tolerance (train it again with a larger one).");
  }
}

Eigen::VectorXd LogLikelihoodOf(const OperatorFlow& f, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) {
  hpn::internal::CheckSizeMatch("FlowHabitLogLikelihood", "actions.cols()", actions.cols(), "states.cols()",
                                states.cols());
  FlowDensityOptions options;
  options.ode = f.Ode();
  Eigen::VectorXd log_p;
  ThrowIfFailed(FlowLogDensity(f.flow, actions, f.Conditions(states, commands), options, &log_p));
  return log_p;
}

template <typename Scalar>
class FlowBlockLogDensity final : public models::BlockLogDensity<Scalar> {
 public:
  using Matrix = typename models::BlockLogDensity<Scalar>::Matrix;
  explicit FlowBlockLogDensity(OperatorFlow flow) : flow_(std::move(flow)) {}
  std::unique_ptr<models::BlockLogDensity<Scalar>> Clone() const override {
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

}  // namespace

Eigen::VectorXd FlowHabitLogLikelihood(const models::HabitModel& habits, int operator_id,
                                       const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                       const Eigen::MatrixXd& actions) {
  return LogLikelihoodOf(FlowOf("FlowHabitLogLikelihood", habits, operator_id), states, commands, actions);
}

Eigen::MatrixXd FlowHabitPrediction(const models::HabitModel& habits, int operator_id, const Eigen::MatrixXd& states,
                                    const Eigen::MatrixXd& commands) {
  const OperatorFlow f = FlowOf("FlowHabitPrediction", habits, operator_id);
  Eigen::MatrixXd actions;
  ThrowIfFailed(SampleFlow(f.flow, Eigen::MatrixXd::Zero(habits.action_dim(), states.cols()),
                           f.Conditions(states, commands), f.Ode(), &actions));
  return actions;
}

template <typename Scalar>
std::unique_ptr<models::BlockLogDensity<Scalar>> MakeFlowHabitLogDensity(const models::HabitModel& habits,
                                                                        int operator_id) {
  return std::make_unique<FlowBlockLogDensity<Scalar>>(FlowOf("MakeFlowHabitLogDensity", habits, operator_id));
}

template std::unique_ptr<models::BlockLogDensity<float>> MakeFlowHabitLogDensity<float>(const models::HabitModel&, int);
template std::unique_ptr<models::BlockLogDensity<double>> MakeFlowHabitLogDensity<double>(const models::HabitModel&,
                                                                                          int);

}  // namespace hpn::inference
