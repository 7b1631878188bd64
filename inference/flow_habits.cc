#include "hpn/inference/flow_habits.h"

#include <stdexcept>
#include <string>

#include "hpn/inference/flow_sampling.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

const models::FlowModel& FlowOf(const char* function, const models::HabitModel& habits, int operator_id) {
  if (!habits.is_flow()) hpn::internal::ThrowInvalidArgument(function, "the habit model is not a flow model.");
  return habits.flow(habits.NetworkIndex(operator_id));
}

OdeOptions Ode(const models::HabitModel& habits) {
  return {OdeMethod::kAdams, habits.spec().flow_tolerance, habits.spec().flow_tolerance};
}

void ThrowIfFailed(const OdeSummary& summary) {
  if (!summary.success) {
    throw std::runtime_error("a flow habit's solve failed (" + summary.message +
                             "); loosen the model's flow_tolerance (hpn train habit --flow-tolerance).");
  }
}

template <typename Scalar>
class FlowBlockLogDensity final : public models::BlockLogDensity<Scalar> {
 public:
  using Matrix = typename models::BlockLogDensity<Scalar>::Matrix;
  FlowBlockLogDensity(const models::HabitModel& habits, int operator_id) : habits_(habits), operator_id_(operator_id) {}
  std::unique_ptr<models::BlockLogDensity<Scalar>> Clone() const override {
    return std::make_unique<FlowBlockLogDensity>(habits_, operator_id_);
  }
  void Evaluate(const Eigen::Ref<const Matrix>& states, const Eigen::Ref<const Matrix>& commands,
                const Eigen::Ref<const Matrix>& actions, Eigen::Ref<Eigen::VectorXd> log_density) override {
    log_density = FlowHabitLogLikelihood(habits_, operator_id_, states.template cast<double>(),
                                         commands.template cast<double>(), actions.template cast<double>());
  }

 private:
  const models::HabitModel& habits_;
  int operator_id_;
};

}  // namespace

Eigen::VectorXd FlowHabitLogLikelihood(const models::HabitModel& habits, int operator_id,
                                       const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                       const Eigen::MatrixXd& actions) {
  constexpr const char* kFunction = "FlowHabitLogLikelihood";
  const models::FlowModel& flow = FlowOf(kFunction, habits, operator_id);
  hpn::internal::CheckSizeMatch(kFunction, "actions.cols()", actions.cols(), "states.cols()", states.cols());
  FlowDensityOptions options;
  options.ode = Ode(habits);
  Eigen::VectorXd log_p;
  ThrowIfFailed(FlowLogDensity(flow, actions, habits.Inputs(operator_id, states, commands), options, &log_p));
  return log_p;
}

Eigen::MatrixXd FlowHabitPrediction(const models::HabitModel& habits, int operator_id, const Eigen::MatrixXd& states,
                                    const Eigen::MatrixXd& commands) {
  const models::FlowModel& flow = FlowOf("FlowHabitPrediction", habits, operator_id);
  Eigen::MatrixXd actions;
  ThrowIfFailed(SampleFlow(flow, Eigen::MatrixXd::Zero(habits.action_dim(), states.cols()),
                           habits.Inputs(operator_id, states, commands), Ode(habits), &actions));
  return actions;
}

template <typename Scalar>
std::unique_ptr<models::BlockLogDensity<Scalar>> MakeFlowHabitLogDensity(const models::HabitModel& habits,
                                                                        int operator_id) {
  FlowOf("MakeFlowHabitLogDensity", habits, operator_id);
  return std::make_unique<FlowBlockLogDensity<Scalar>>(habits, operator_id);
}

template std::unique_ptr<models::BlockLogDensity<float>> MakeFlowHabitLogDensity<float>(const models::HabitModel&, int);
template std::unique_ptr<models::BlockLogDensity<double>> MakeFlowHabitLogDensity<double>(const models::HabitModel&,
                                                                                          int);

}  // namespace hpn::inference
