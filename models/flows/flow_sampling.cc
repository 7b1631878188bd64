#include "hpn/models/flows/flow_sampling.h"

#include <stdexcept>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

nlohmann::json FlowDensityOptions::ToJson() const {
  return {{"method", ToString(ode.method)},
          {"rtol", ode.rtol},
          {"atol", ode.atol},
          {"trace", ToString(trace)},
          {"seed", seed}};
}

namespace {

// Conditions in the field's units; checks their shape against the flow and the batch.
Eigen::MatrixXd NormalizedConditions(const char* function, const FlowModel& flow, const Eigen::MatrixXd& c,
                                     int64_t n) {
  hpn::internal::CheckSizeMatch(function, "c.rows()", c.rows(), "condition_dim", flow.field.condition_dim());
  if (c.rows() == 0) return Eigen::MatrixXd(0, n);
  hpn::internal::CheckSizeMatch(function, "c.cols()", c.cols(), "the number of points", n);
  hpn::internal::CheckAllFinite(function, "c", c);
  return flow.condition.Normalize(c);
}

}  // namespace

ode::OdeSummary SampleFlow(const FlowModel& flow, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& c,
                      const ode::OdeOptions& ode, Eigen::MatrixXd* samples, const std::vector<double>& output_times,
                      std::vector<Eigen::MatrixXd>* snapshots) {
  constexpr const char* kFunction = "SampleFlow";
  hpn::internal::CheckSizeMatch(kFunction, "x0.rows()", x0.rows(), "state_dim", flow.field.state_dim());
  const Eigen::MatrixXd condition = NormalizedConditions(kFunction, flow, c, x0.cols());
  VelocityField::Workspace ws;
  Eigen::MatrixXd x = x0;
  const ode::OdeSummary summary = ode::CvodeIntegrator(ode).Integrate(
      [&](double t, const Eigen::Ref<const Eigen::MatrixXd>& state, Eigen::Ref<Eigen::MatrixXd> v) {
        flow.field.EvaluateBatch(t, state, condition, v, &ws);
      },
      &x, 0.0, 1.0, output_times, snapshots);
  *samples = flow.state.Denormalize(x);
  if (snapshots != nullptr) {
    for (Eigen::MatrixXd& s : *snapshots) s = flow.state.Denormalize(s);
  }
  return summary;
}

ode::OdeSummary FlowLogDensity(const FlowModel& flow, const Eigen::MatrixXd& y, const Eigen::MatrixXd& c,
                          const FlowDensityOptions& options, Eigen::VectorXd* log_p) {
  constexpr const char* kFunction = "FlowLogDensity";
  hpn::internal::CheckSizeMatch(kFunction, "y.rows()", y.rows(), "state_dim", flow.field.state_dim());
  hpn::internal::CheckAllFinite(kFunction, "y", y);
  const int64_t n = y.cols();
  const Eigen::MatrixXd condition = NormalizedConditions(kFunction, flow, c, n);
  Eigen::MatrixXd probes;
  if (options.trace == TraceEstimator::kHutchinson) {
    std::mt19937_64 rng(options.seed);
    probes = Eigen::MatrixXd::NullaryExpr(y.rows(), n, [&] { return Uniform01(rng) < 0.5 ? -1.0 : 1.0; });
  }
  VelocityField::Workspace ws;
  const ode::OdeSummary summary = ode::CvodeIntegrator(options.ode).LogDensity(
      [&](double t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> v,
          Eigen::Ref<Eigen::VectorXd> trace) {
        flow.field.EvaluateBatchWithTrace(t, x, condition, v, trace, &ws,
                                          options.trace == TraceEstimator::kHutchinson ? &probes : nullptr);
      },
      flow.state.Normalize(y), [&flow](const Eigen::VectorXd& x0) { return SourceLogDensity(flow, x0); },
      log_p);
  // The change of variables y = mean + scale * x.
  log_p->array() -= flow.state.scale.array().log().sum();
  return summary;
}

std::function<Eigen::VectorXd(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&)>
MakeFlowPhysicsLikelihood(const FlowModel& flow, const FlowDensityOptions& options) {
  return [&flow, options](const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                          const Eigen::MatrixXd& next_states) {
    Eigen::MatrixXd c(states.rows() + actions.rows(), states.cols());
    c << states, actions;
    Eigen::VectorXd log_p;
    const ode::OdeSummary summary = FlowLogDensity(flow, next_states - states, c, options, &log_p);
    if (!summary.success) {
      throw std::runtime_error("the flow's density solve failed (" + summary.message +
                               "); loosen the ODE tolerances (rtol, atol) or raise the step limit.");
    }
    return log_p;
  };
}

}  // namespace hpn::models
