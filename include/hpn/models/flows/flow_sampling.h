// hpn/models/flows/flow_sampling.h: sampling and exact log-densities of a FlowModel with
// CVODE (docs/method.md §5); the ODE is hpn::ode's CvodeIntegrator.
//
// Both work in data units: SampleFlow maps source draws to data points, FlowLogDensity
// gives log p(y | c) = log p0(x0) - integral of tr dv/dx - sum log state.scale, with the
// trace exact (d tangent passes) or by Hutchinson's estimator (Rademacher probes drawn
// from `seed`, fixed over the solve).
//
//   FlowDensityOptions options;               // Adams, rtol = atol = 1e-5, exact trace
//   Eigen::VectorXd log_p;
//   ode::OdeSummary s = FlowLogDensity(flow, y, c, options, &log_p);
#ifndef HPN_MODELS_FLOWS_FLOW_SAMPLING_H_
#define HPN_MODELS_FLOWS_FLOW_SAMPLING_H_

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/ode/cvode_integrator.h"

namespace hpn::models {

enum class TraceEstimator { kExact, kHutchinson };
HPN_ENUM_NAMES(TraceEstimator, ParseTraceEstimator, "trace", {TraceEstimator::kExact, "exact"}, {TraceEstimator::kHutchinson, "hutchinson"})

struct FlowDensityOptions {
  ode::OdeOptions ode{ode::OdeMethod::kAdams, 1e-5, 1e-5};
  TraceEstimator trace = TraceEstimator::kExact;
  uint64_t seed = 0;  // Hutchinson's probes

  nlohmann::json ToJson() const;
};

// x0: source draws in the flow's state units (d x N), e.g. SampleSource(flow, N, rng);
// c: conditions in data units (condition_dim x N, 0 rows if none). Returns the data
// points y (d x N) in *samples and the solver's summary; output_times/snapshots as
// ode::CvodeIntegrator::Integrate, the snapshots in data units. Throws as CvodeIntegrator
// and std::invalid_argument for shapes that disagree with the flow.
ode::OdeSummary SampleFlow(const FlowModel& flow, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& c,
                           const ode::OdeOptions& ode, Eigen::MatrixXd* samples,
                           const std::vector<double>& output_times = {},
                           std::vector<Eigen::MatrixXd>* snapshots = nullptr);

// log p(y_i | c_i) for every column. Throws std::domain_error for a non-finite y or c.
ode::OdeSummary FlowLogDensity(const FlowModel& flow, const Eigen::MatrixXd& y, const Eigen::MatrixXd& c,
                               const FlowDensityOptions& options, Eigen::VectorXd* log_p);

// The physics factor l_phys = log p(z' | z, a) of a physics flow (y = z' - z, c = [z; a]),
// as the reverse scorer's ReverseScoringOptions::physics takes it (`hpn score --physics
// flow`): log p of every column of (states, actions, next states). `flow` must outlive the
// returned function, which is thread-safe (one workspace per call). A solve that fails is
// an error (std::runtime_error), since a missing likelihood cannot be ranked.
std::function<Eigen::VectorXd(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&)>
MakeFlowPhysicsLikelihood(const FlowModel& flow, const FlowDensityOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_FLOWS_FLOW_SAMPLING_H_
