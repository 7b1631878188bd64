#include "hpn/models/normalizer.h"

#include "hpn/internal/check.h"

namespace hpn::models {

Normalizer Normalizer::Identity(int dim) {
  return {Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim)};
}

Normalizer Normalizer::Fit(const Eigen::MatrixXd& samples, double min_scale) {
  if (samples.cols() == 0) {
    hpn::internal::ThrowInvalidArgument("Normalizer::Fit", "samples has no columns.");
  }
  Normalizer n;
  n.mean = samples.rowwise().mean();
  n.scale = ((samples.colwise() - n.mean).array().square().rowwise().sum() /
             static_cast<double>(samples.cols()))
                .sqrt();
  for (int i = 0; i < n.scale.size(); ++i) {
    if (!(n.scale[i] >= min_scale)) n.scale[i] = 1.0;
  }
  return n;
}

}  // namespace hpn::models
