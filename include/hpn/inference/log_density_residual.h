// hpn/inference/log_density_residual.h: a log-density as a least-squares residual, for
// the factors whose density has no residual of its own (a mixture habit, a mixture state
// prior):
//
//   w = sqrt(2 (c - l)),   c = bound + kLogDensityMargin > l everywhere
//   1/2 w^2 = c - l        so Ceres' and Ipopt's 1/2 |w|^2 is -l up to the constant c,
//                          and l = -|w|^2 / 2 + c (the factor's log_normalizer() is c).
//
// The margin of one nat keeps the square root away from 0, where its derivative is
// infinite; any constant would give the same minimiser.
#ifndef HPN_INFERENCE_LOG_DENSITY_RESIDUAL_H_
#define HPN_INFERENCE_LOG_DENSITY_RESIDUAL_H_

#include <cmath>

namespace hpn::inference {

inline constexpr double kLogDensityMargin = 1.0;

// c for a density whose log never exceeds `bound`.
inline double LogDensityConstant(double bound) { return bound + kLogDensityMargin; }

// w from l and c; false where l is not below c (a bound that does not hold, or NaN).
template <typename T>
bool LogDensityResidual(const T& log_density, double constant, T* residual) {
  using std::sqrt;
  const T gap = T(constant) - log_density;
  if (!(gap > T(0.0))) return false;
  *residual = sqrt(T(2.0) * gap);
  return true;
}

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_LOG_DENSITY_RESIDUAL_H_
