// hpn/studies/flow_toy_experiment.h: flow experiment (a) of docs/method.md §5, the 2-D toys
// of the public OT-CFM reference.
//
// Trains a velocity field (3 hidden layers of `width`, SELU, as the reference) from
// `source` to `target` with icfm or otcfm, then samples 2000 particles with CVODE at
// rtol = atol = 1e-4 and measures W2 (exact OT) against 2000 fresh target samples and the
// NFE of the solve. Deterministic for a seed.
//
//   FlowToyOptions options;  options.training.method = FlowMatchingMethod::kIcfm;
//   FlowToyResult r = RunFlowToy(options);   r.ToJson()["w2"], ["nfe"], ["iterations_per_second"]
#ifndef HPN_STUDIES_FLOW_TOY_EXPERIMENT_H_
#define HPN_STUDIES_FLOW_TOY_EXPERIMENT_H_

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/ode/cvode_integrator.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/flows/flow_model.h"

namespace hpn::studies {

struct FlowToyOptions {
  models::ToyDistribution source = models::ToyDistribution::kEightGaussians;
  models::ToyDistribution target = models::ToyDistribution::kMoons;
  int width = 64;
  models::FlowMatchingOptions training;       // method, iterations, batch, sigma, seed
  int eval_samples = 2000;
  ode::OdeOptions ode{ode::OdeMethod::kAdams, 1e-4, 1e-4};
  std::vector<double> trajectory_times = {0.25, 0.5, 0.75};  // snapshots for plots

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct FlowToyResult {
  models::FlowModel flow;
  models::FlowMatchingSummary training;
  ode::OdeSummary sampling;
  double sampling_seconds = 0.0;
  double w2 = 0.0;
  Eigen::MatrixXd source_samples;              // 2 x eval_samples, t = 0
  Eigen::MatrixXd samples;                     // generated, t = 1
  Eigen::MatrixXd target_samples;              // fresh target draws the W2 is against
  std::vector<Eigen::MatrixXd> trajectory;     // at trajectory_times

  // {"w2", "nfe", "iterations_per_second", "plan_ms", "final_loss", "sampling": {...},
  //  "training": {...}}
  nlohmann::json ToJson() const;
};

// Throws std::invalid_argument for bad options (e.g. a moons source).
FlowToyResult RunFlowToy(const FlowToyOptions& options);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_FLOW_TOY_EXPERIMENT_H_
