// hpn/models/dynamics/state_density_fit.h: fitting the state prior p(z)
// (densities/state_density.h) to the states the corpus visits, by expectation maximisation
// from k-means++ means.
//
//   StateDensityOptions o;  o.components = 8;
//   densities::StateDensity prior = FitStateDensity(train.Flatten().states, o).density;
#ifndef HPN_MODELS_STATE_DENSITY_FIT_H_
#define HPN_MODELS_STATE_DENSITY_FIT_H_

#include <cstdint>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/densities/state_density.h"

namespace hpn::models {

struct StateDensityOptions {
  int components = 8;
  int max_iterations = 200;
  double tolerance = 1e-7;  // stop when the mean log-likelihood gains less than this
  double min_sigma = 0.01;  // each component's scale floor, in standard deviations of the states
  uint64_t seed = 0;        // of the k-means++ initial means

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct StateDensityFit {
  densities::StateDensity density;
  int iterations = 0;
  bool converged = false;
  double mean_log_likelihood = 0.0;  // on the fitted states, nats per state
};

// Throws std::invalid_argument for bad options or fewer states than components,
// std::domain_error for a non-finite state.
StateDensityFit FitStateDensity(const Eigen::MatrixXd& states, const StateDensityOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_STATE_DENSITY_FIT_H_
