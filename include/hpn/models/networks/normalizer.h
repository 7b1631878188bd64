// hpn/models/networks/normalizer.h: per-dimension affine standardisation, x_n = (x - mean) / scale.
//
// Networks see standardised inputs and predict standardised targets; the normaliser is
// part of the model (saved with it), so predictions are always in the data's units.
#ifndef HPN_MODELS_NORMALIZER_H_
#define HPN_MODELS_NORMALIZER_H_

#include <Eigen/Core>

namespace hpn::models {

struct Normalizer {
  Eigen::VectorXd mean;
  Eigen::VectorXd scale;  // positive

  int dim() const { return static_cast<int>(mean.size()); }

  // Identity on `dim` dimensions.
  static Normalizer Identity(int dim);
  // Mean and standard deviation of samples (one per column); a dimension whose spread
  // is below min_scale gets scale 1, so constant inputs pass through unchanged.
  static Normalizer Fit(const Eigen::MatrixXd& samples, double min_scale = 1e-8);
  // Fit on the first `leading` rows only; the rest (e.g. one-hot codes) pass through.
  static Normalizer FitLeading(const Eigen::MatrixXd& samples, int leading);

  Eigen::MatrixXd Normalize(const Eigen::MatrixXd& x) const {
    return (x.colwise() - mean).array().colwise() / scale.array();
  }
  Eigen::MatrixXd Denormalize(const Eigen::MatrixXd& x) const {
    return (x.array().colwise() * scale.array()).matrix().colwise() + mean;
  }
};

}  // namespace hpn::models

#endif  // HPN_MODELS_NORMALIZER_H_
