// hpn/studies/flow_toy_experiment.h: flow experiment (a) of docs/method.md §5, the 2-D toys
// of the public OT-CFM reference.
//
// Trains a velocity field (3 hidden layers of `width`, SELU, as the reference) from
// `source` to `target` with icfm or otcfm, then samples 2000 particles with CVODE at
// rtol = atol = 1e-4 and measures W2 (exact OT) against 2000 fresh target samples and the
// NFE of the solve. Deterministic for a seed.
//
//   FlowToyOptions options;  options.training.method = FlowMatchingMethod::kIcfm;
//   FlowToyResult r = RunFlowToy(options);   FlowToyFigures::Of(r).w2, .nfe, .iterations_per_second
#ifndef HPN_STUDIES_FLOW_TOY_EXPERIMENT_H_
#define HPN_STUDIES_FLOW_TOY_EXPERIMENT_H_

#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/ode/cvode_integrator.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/internal/json_fields.h"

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

  nlohmann::json ToJson() const;  // its FlowToyFigures
};

// A toy run's figures, without its samples and model.
struct FlowToyFigures {
  double w2 = 0.0;
  long nfe = 0;                       // the sampling solve's right-hand side evaluations
  double iterations_per_second = 0.0;
  double plan_ms = 0.0;               // OT plan time per training iteration
  double final_loss = 0.0;
  double sampling_seconds = 0.0;
  ode::OdeSummary sampling;
  models::FlowMatchingSummary training;

  static FlowToyFigures Of(const FlowToyResult& result);
  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using F = FlowToyFigures;
    return std::tuple{JsonField{"w2", &F::w2}, JsonField{"nfe", &F::nfe},
                      JsonField{"iterations_per_second", &F::iterations_per_second}, JsonField{"plan_ms", &F::plan_ms},
                      JsonField{"final_loss", &F::final_loss}, JsonField{"sampling/seconds", &F::sampling_seconds},
                      JsonField{"sampling/ode", &F::sampling}, JsonField{"training", &F::training}};
  }
};

// Throws std::invalid_argument for bad options (e.g. a moons source).
FlowToyResult RunFlowToy(const FlowToyOptions& options);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_FLOW_TOY_EXPERIMENT_H_
