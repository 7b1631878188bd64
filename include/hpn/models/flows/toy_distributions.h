// hpn/models/flows/toy_distributions.h: the 2-D toys of the public OT-CFM reference (docs/method.md §5).
//
//   standard_normal  N(0, I)
//   8gaussians       centres 5 (cos k pi/4, sin k pi/4), k = 0..7, equally likely, each
//                    with covariance sqrt(0.1) I (as the reference: noise std 0.1^(1/4))
//   moons            two moons: n/2 points per arc at evenly spaced angles, one U[0, 0.2)
//                    shift added to both coordinates of a point, then 3 x - 1
//
// Sampling is seeded; log-densities exist for the two sources (the density pass of a
// flow ends there), not for the moons, whose points lie on arcs.
//
//   Eigen::MatrixXd x = hpn::models::SampleToy(hpn::models::ToyDistribution::kMoons, 256, rng);
#ifndef HPN_MODELS_TOY_DISTRIBUTIONS_H_
#define HPN_MODELS_TOY_DISTRIBUTIONS_H_

#include <random>
#include <string_view>

#include <Eigen/Core>

#include "hpn/internal/enum_names.h"
#include "hpn/models/flows/flow_matching.h"

namespace hpn::models {

enum class ToyDistribution { kStandardNormal, kEightGaussians, kMoons };
HPN_ENUM_NAMES(ToyDistribution, ParseToyDistribution, "distribution", {ToyDistribution::kStandardNormal, "standard_normal"}, {ToyDistribution::kEightGaussians, "8gaussians"}, {ToyDistribution::kMoons, "moons"}, {ToyDistribution::kStandardNormal, "normal"})

// 2 x count samples.
Eigen::MatrixXd SampleToy(ToyDistribution toy, int count, std::mt19937_64& rng);

// log p(x) of a 2-D point; throws std::invalid_argument for the moons (no density).
double ToyLogDensity(ToyDistribution toy, const Eigen::VectorXd& x);

// Flow-matching pairs from a toy source to a toy target, no conditions.
class ToyFlowData : public FlowMatchingData {
 public:
  ToyFlowData(ToyDistribution source, ToyDistribution target) : source_(source), target_(target) {}
  void Draw(int count, std::mt19937_64& rng, Eigen::MatrixXd* x0, Eigen::MatrixXd* x1, Eigen::MatrixXd* c) override;

 private:
  ToyDistribution source_, target_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_TOY_DISTRIBUTIONS_H_
