#include "hpn/inference/feasible_set.h"

#include <boost/math/distributions/chi_squared.hpp>

#include "hpn/internal/check.h"

namespace hpn::inference {

FeasibleSet::FeasibleSet(int state_dim, double probability) : state_dim_(state_dim), probability_(probability) {
  hpn::internal::CheckPositive("FeasibleSet", "state_dim", state_dim);
  hpn::internal::CheckInRange("FeasibleSet", "probability", probability, 1e-9, 1.0 - 1e-12);
  radius2_ = boost::math::quantile(boost::math::chi_squared(static_cast<double>(state_dim)), probability);
}

}  // namespace hpn::inference
