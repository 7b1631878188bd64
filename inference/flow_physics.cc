#include "hpn/inference/flow_physics.h"

#include <stdexcept>
#include <string>

namespace hpn::inference {

PhysicsLogLikelihood MakeFlowPhysicsLikelihood(const models::FlowModel& flow,
                                               const models::FlowDensityOptions& options) {
  return [&flow, options](const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                          const Eigen::MatrixXd& next_states) {
    Eigen::MatrixXd c(states.rows() + actions.rows(), states.cols());
    c << states, actions;
    Eigen::VectorXd log_p;
    const ode::OdeSummary summary = models::FlowLogDensity(flow, next_states - states, c, options, &log_p);
    if (!summary.success) {
      throw std::runtime_error("the flow's density solve failed (" + summary.message +
                               "); loosen the ODE tolerances (rtol, atol) or raise the step limit.");
    }
    return log_p;
  };
}

}  // namespace hpn::inference
