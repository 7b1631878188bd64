#include "hpn/models/networks/normalizer.h"

#include <utility>

#include "hpn/internal/check.h"
#include "hpn/statistics.h"

namespace hpn::models {

Normalizer Normalizer::Identity(int dim) {
  return {Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim)};
}

Normalizer Normalizer::Fit(const Eigen::MatrixXd& samples, double min_scale) {
  if (samples.cols() == 0) {
    hpn::internal::ThrowInvalidArgument("Normalizer::Fit", "samples has no columns.");
  }
  Normalizer n;
  RowMoments moments = RowMeanAndPopulationStd(samples);
  n.mean = std::move(moments.mean);
  n.scale = std::move(moments.std);
  for (int i = 0; i < n.scale.size(); ++i) {
    if (!(n.scale[i] >= min_scale)) n.scale[i] = 1.0;
  }
  return n;
}

Normalizer Normalizer::FitLeading(const Eigen::MatrixXd& samples, int leading) {
  hpn::internal::CheckInRange("Normalizer::FitLeading", "leading", leading, 0, static_cast<int>(samples.rows()));
  Normalizer n = Identity(static_cast<int>(samples.rows()));
  if (leading == 0) return n;
  const Normalizer fitted = Fit(samples.topRows(leading));
  n.mean.head(leading) = fitted.mean;
  n.scale.head(leading) = fitted.scale;
  return n;
}

}  // namespace hpn::models
