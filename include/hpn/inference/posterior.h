// hpn/inference/posterior.h: the posterior over candidate pasts (docs/method.md §2).
//
// Given the log joint L(m) of each of M candidates under one prior choice,
//
//   p(m) = exp(L(m)) / sum_j exp(L(m_j)),
//
// computed by log-sum-exp around the largest term, so gaps of 1e4 in log-likelihood
// neither overflow nor lose the winner. This is the only place in hpn that normalises
// candidate scores. Compare candidates in log space: masses near 1 round to exactly 1.
//
//   hpn::inference::Posterior p = hpn::inference::Posterior::FromLogJoint(log_joint);
//   double mass_on_truth = p.Mass(true_index);
#ifndef HPN_INFERENCE_POSTERIOR_H_
#define HPN_INFERENCE_POSTERIOR_H_

#include <Eigen/Core>

namespace hpn::inference {

// log sum_i exp(x_i). -Inf entries contribute nothing; all -Inf gives -Inf.
// Throws std::invalid_argument if x is empty, std::domain_error on NaN or +Inf.
double LogSumExp(const Eigen::VectorXd& x);

class Posterior {
 public:
  // Throws std::invalid_argument for an empty set, std::domain_error for a NaN or
  // +Inf entry, or if every candidate has log joint -Inf (no candidate is possible).
  static Posterior FromLogJoint(const Eigen::VectorXd& log_joint);

  int size() const { return static_cast<int>(log_probabilities_.size()); }
  const Eigen::VectorXd& log_probabilities() const { return log_probabilities_; }
  double log_normalizer() const { return log_normalizer_; }
  double Mass(int candidate) const;
  // Index of the most probable candidate (the first, on ties).
  int Argmax() const;

 private:
  Eigen::VectorXd log_probabilities_;
  double log_normalizer_ = 0.0;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_POSTERIOR_H_
