// hpn/inference/feasible_set.h: the physics-feasible set F of docs/method.md §2, the one
// chi-square test in hpn.
//
//   F = { (z, a) : |(f(z, a) - z') / sigma_f|^2 <= chi2_{d, p} }
//
// with d = dim z and p the coverage (0.99 by default): under f's own noise model a true
// past falls inside F with probability p. The scorer's gt_feasible, the feasible
// candidates' check and the Ipopt constraint of the habit-likely past all read this.
//
//   hpn::inference::FeasibleSet F(dynamics.state_dim());        // p = 0.99
//   bool inside = F.Contains(dynamics.noise().Mahalanobis2(r));
#ifndef HPN_INFERENCE_FEASIBLE_SET_H_
#define HPN_INFERENCE_FEASIBLE_SET_H_

namespace hpn::inference {

class FeasibleSet {
 public:
  // Throws std::domain_error for dim < 1 or a probability outside (0, 1).
  explicit FeasibleSet(int state_dim, double probability = 0.99);

  int state_dim() const { return state_dim_; }
  double probability() const { return probability_; }
  // chi2_{d, p}: the bound on the squared Mahalanobis distance.
  double radius2() const { return radius2_; }
  // `tolerance` (absolute, in the same units) allows for a solver's constraint tolerance.
  bool Contains(double mahalanobis2, double tolerance = 0.0) const { return mahalanobis2 <= radius2_ + tolerance; }

 private:
  int state_dim_;
  double probability_;
  double radius2_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_FEASIBLE_SET_H_
