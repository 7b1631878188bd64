#include "hpn/densities/state_density.h"

#include "hpn/internal/check.h"

namespace hpn::densities {

StateDensity::StateDensity(MixtureHead head, Eigen::VectorXd y) : head_(std::move(head)), y_(std::move(y)) {
  hpn::internal::CheckSizeMatch("StateDensity", "y", y_.size(), "the head's raw_dim()", head_.raw_dim());
  hpn::internal::CheckAllFinite("StateDensity", "y", y_);
}

Eigen::VectorXd StateDensity::LogDensity(const Eigen::MatrixXd& states) const {
  hpn::internal::CheckSizeMatch("StateDensity::LogDensity", "states.rows()", states.rows(), "dim()", dim());
  return head_.LogDensityBlock(y_.replicate(1, states.cols()), states);
}

}  // namespace hpn::densities
