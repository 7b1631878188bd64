#include "hpn/models/flows/toy_distributions.h"

#include <cmath>
#include <numbers>
#include <string>

#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

constexpr double kCentreRadius = 5.0;
const double kEightGaussiansVariance = std::sqrt(0.1);
constexpr double kMoonsShift = 0.2;

}  // namespace

Eigen::MatrixXd SampleToy(ToyDistribution toy, int count, std::mt19937_64& rng) {
  hpn::internal::CheckPositive("SampleToy", "count", count);
  Eigen::MatrixXd x(2, count);
  switch (toy) {
    case ToyDistribution::kStandardNormal:
      for (int i = 0; i < count; ++i) x.col(i) << StandardNormal(rng), StandardNormal(rng);
      break;
    case ToyDistribution::kEightGaussians: {
      const double noise = std::sqrt(kEightGaussiansVariance);
      for (int i = 0; i < count; ++i) {
        const int k = static_cast<int>(std::min(7.0, std::floor(8.0 * Uniform01(rng))));
        const double angle = k * std::numbers::pi / 4.0;
        x.col(i) << kCentreRadius * std::cos(angle) + noise * StandardNormal(rng),
            kCentreRadius * std::sin(angle) + noise * StandardNormal(rng);
      }
      break;
    }
    case ToyDistribution::kMoons: {
      const int half = count / 2;
      const auto angle = [](int i, int n) { return n > 1 ? std::numbers::pi * i / (n - 1) : 0.0; };
      for (int i = 0; i < count; ++i) {
        Eigen::Vector2d p;
        if (i < half) {
          const double a = angle(i, half);
          p << std::cos(a), std::sin(a);
        } else {
          const double a = angle(i - half, count - half);
          p << 1.0 - std::cos(a), 1.0 - std::sin(a) - 0.5;
        }
        p.array() += kMoonsShift * Uniform01(rng);
        x.col(i) = 3.0 * p.array() - 1.0;
      }
      break;
    }
  }
  return x;
}

double ToyLogDensity(ToyDistribution toy, const Eigen::VectorXd& x) {
  hpn::internal::CheckSizeMatch("ToyLogDensity", "x.size()", x.size(), "2", 2);
  static const densities::DiagonalGaussian standard_normal(Eigen::Vector2d::Ones());
  static const densities::DiagonalGaussian component(Eigen::Vector2d::Constant(std::sqrt(kEightGaussiansVariance)));
  switch (toy) {
    case ToyDistribution::kStandardNormal: return standard_normal.LogDensity(x);
    case ToyDistribution::kEightGaussians: {
      // log (1/8) sum_k N(x; centre_k, s I), summed stably.
      double terms[8], peak = -std::numeric_limits<double>::infinity();
      for (int k = 0; k < 8; ++k) {
        const double angle = k * std::numbers::pi / 4.0;
        const Eigen::Vector2d centre(kCentreRadius * std::cos(angle), kCentreRadius * std::sin(angle));
        terms[k] = component.LogDensity(x - centre);
        peak = std::max(peak, terms[k]);
      }
      double sum = 0.0;
      for (double term : terms) sum += std::exp(term - peak);
      return peak + std::log(sum / 8.0);
    }
    case ToyDistribution::kMoons:
      hpn::internal::ThrowInvalidArgument("ToyLogDensity", "the moons have no density (their points lie on arcs).");
  }
  return 0.0;
}

void ToyFlowData::Draw(int count, std::mt19937_64& rng, Eigen::MatrixXd* x0, Eigen::MatrixXd* x1,
                       Eigen::MatrixXd* c) {
  *x0 = SampleToy(source_, count, rng);
  *x1 = SampleToy(target_, count, rng);
  c->resize(0, count);
}

}  // namespace hpn::models
