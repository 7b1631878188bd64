#include "hpn/models/dynamics/state_density_fit.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hpn/internal/check.h"
#include "hpn/models/networks/normalizer.h"
#include "hpn/rng.h"

namespace hpn::models {

void StateDensityOptions::Validate() const {
  constexpr const char* kFunction = "StateDensityOptions";
  hpn::internal::CheckPositive(kFunction, "components", components);
  hpn::internal::CheckPositive(kFunction, "max_iterations", max_iterations);
  hpn::internal::CheckNonNegative(kFunction, "tolerance", tolerance);
  hpn::internal::CheckPositive(kFunction, "min_sigma", min_sigma);
}

nlohmann::json StateDensityOptions::ToJson() const {
  return {{"density", "mixture"}, {"components", components}, {"max_iterations", max_iterations},
          {"tolerance", tolerance}, {"min_sigma", min_sigma},     {"seed", seed}};
}

namespace {

// k-means++ seeding: the first mean uniformly, each next one with probability
// proportional to its squared distance from the nearest mean so far.
Eigen::MatrixXd KMeansPlusPlus(const Eigen::MatrixXd& x, int components, std::mt19937_64& rng) {
  const Eigen::Index n = x.cols();
  Eigen::MatrixXd means(x.rows(), components);
  means.col(0) = x.col(static_cast<Eigen::Index>(Uniform01(rng) * static_cast<double>(n)) % n);
  Eigen::VectorXd nearest = (x.colwise() - means.col(0)).colwise().squaredNorm().transpose();
  for (int c = 1; c < components; ++c) {
    const double total = nearest.sum();
    Eigen::Index pick = n - 1;
    if (total > 0.0) {
      double target = Uniform01(rng) * total;
      for (Eigen::Index i = 0; i < n; ++i) {
        target -= nearest[i];
        if (target < 0.0) {
          pick = i;
          break;
        }
      }
    }
    means.col(c) = x.col(pick);
    nearest = nearest.cwiseMin((x.colwise() - means.col(c)).colwise().squaredNorm().transpose());
  }
  return means;
}

}  // namespace

StateDensityFit FitStateDensity(const Eigen::MatrixXd& states, const StateDensityOptions& options) {
  constexpr const char* kFunction = "FitStateDensity";
  options.Validate();
  hpn::internal::CheckAllFinite(kFunction, "states", states);
  if (states.cols() < options.components) {
    hpn::internal::ThrowInvalidArgument(kFunction, "there are " + std::to_string(states.cols()) +
                                                       " states, fewer than the " +
                                                       std::to_string(options.components) + " components.");
  }
  const int num = options.components;
  const Eigen::Index n = states.cols();
  const Eigen::VectorXd spread = Normalizer::Fit(states).scale;
  const Eigen::VectorXd floor = options.min_sigma * spread;
  const densities::MixtureHead head(num, floor);
  std::mt19937_64 rng(DeriveSeed(options.seed, 0x7072696f72));
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(num, 1.0 / num);
  Eigen::MatrixXd means = KMeansPlusPlus(states, num, rng);
  Eigen::MatrixXd sigma = spread.cwiseMax(floor * 2.0).replicate(1, num);

  StateDensityFit fit;
  double previous = -std::numeric_limits<double>::infinity();
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const Eigen::MatrixXd y = head.Pack(weights, means, sigma).replicate(1, n);
    const double mean_log_likelihood = head.LogDensityBlock(y, states).mean();
    fit.iterations = iteration;
    if (std::abs(mean_log_likelihood - previous) < options.tolerance) {
      fit.converged = true;
      break;
    }
    previous = mean_log_likelihood;
    // E step, then the M step's weighted moments; an emptied component keeps its mean and
    // scales, with the weight it has (EM's own, about 0).
    const Eigen::MatrixXd r = head.Responsibilities(y, states);
    for (int c = 0; c < num; ++c) {
      const double mass = r.row(c).sum();
      weights[c] = std::max(mass, 1e-300) / static_cast<double>(n);
      if (mass < 1e-9) continue;
      means.col(c) = states * r.row(c).transpose() / mass;
      const Eigen::MatrixXd centred = states.colwise() - means.col(c);
      sigma.col(c) = ((centred.array().square().rowwise() * r.row(c).array()).rowwise().sum() / mass)
                         .sqrt()
                         .matrix()
                         .cwiseMax(floor * (1.0 + 1e-6));
    }
    weights /= weights.sum();
  }
  fit.density = densities::StateDensity(head, head.Pack(weights, means, sigma));
  fit.mean_log_likelihood = fit.density.LogDensity(states).mean();  // of the parameters returned
  return fit;
}

}  // namespace hpn::models
