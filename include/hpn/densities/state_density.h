// hpn/densities/state_density.h: the state prior p(z) of docs/method.md §2, a mixture of C
// diagonal Gaussians over the states the corpus visits, fitted by expectation
// maximisation (models/dynamics/state_density_fit.h).
//
//   log p(z) = logsumexp_c [ log w_c + sum_i log N(z_i; mu_ci, sigma_ci^2) ]
//
// It is the mixture of MixtureHead (mixture_head.h) with a constant output: one statement
// of the mixture's arithmetic serves the habits and the state prior. The scorer adds
// l_prior(m) = log p(z_m) to every prior choice's log joint, and the MAP past maximises
// the same term (PastProblem::WithStateDensity), so both read one objective.
//
//   StateDensity prior(head, y);   // or models::FitStateDensity(states, options).density
//   Eigen::VectorXd l = prior.LogDensity(candidate_states);
#ifndef HPN_DENSITIES_STATE_DENSITY_H_
#define HPN_DENSITIES_STATE_DENSITY_H_

#include <vector>

#include <Eigen/Core>

#include "hpn/densities/mixture_head.h"

namespace hpn::densities {

class StateDensity {
 public:
  StateDensity() = default;
  // head: the mixture over dim() states; y: its constant output [logits; means; log-scales].
  StateDensity(MixtureHead head, Eigen::VectorXd y);

  int dim() const { return head_.dim(); }
  int components() const { return head_.components(); }
  const MixtureHead& head() const { return head_; }
  const Eigen::VectorXd& parameters() const { return y_; }

  // log p(z) of one state; T may be ceres::Jet.
  template <typename T>
  T LogDensity(const T* state) const {
    std::vector<T> y(y_.size());
    for (Eigen::Index i = 0; i < y_.size(); ++i) y[i] = T(y_[i]);
    return head_.LogDensity(y.data(), state);
  }
  // log p(z) of every column.
  Eigen::VectorXd LogDensity(const Eigen::MatrixXd& states) const;
  // >= log p(z) everywhere (the head's bound).
  double LogDensityBound() const { return head_.LogDensityBound(); }

 private:
  MixtureHead head_;
  Eigen::VectorXd y_;
};

}  // namespace hpn::densities

#endif  // HPN_DENSITIES_STATE_DENSITY_H_
