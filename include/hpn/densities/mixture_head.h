// hpn/densities/mixture_head.h: a mixture of C diagonal Gaussians read off a network's
// output, the mixture-density habit of docs/method.md §2.
//
//   network output y = [logits (C); means (C x d); log-scales t (C x d)]   (action units)
//   w_c       = softmax(logits)_c
//   sigma_cd  = min_sigma_d + exp(t_cd)
//   log p(a)  = logsumexp_c [ log w_c + sum_d log N(a_d; mu_cd, sigma_cd^2) ]   (constants kept)
//
// The floor min_sigma keeps a component from collapsing onto a point, and bounds the
// density: log p(a) <= LogDensityBound() = sum_d (-1/2 log 2 pi - log min_sigma_d), since
// p is an average of densities none of which exceeds its peak. That bound is what lets a
// least-squares solver minimise -log p (the habit factor, factors.h).
//
//   hpn::densities::MixtureHead head(3, min_sigma);
//   double l = head.LogDensity(y.data(), action.data());
#ifndef HPN_DENSITIES_MIXTURE_HEAD_H_
#define HPN_DENSITIES_MIXTURE_HEAD_H_

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

namespace hpn::densities {

class MixtureHead {
 public:
  MixtureHead() = default;
  // Throws std::invalid_argument for components < 1, std::domain_error for a floor that
  // is not positive and finite.
  MixtureHead(int components, Eigen::VectorXd min_sigma);

  int components() const { return components_; }
  int dim() const { return static_cast<int>(min_sigma_.size()); }
  // Rows of the network output the head reads: C (1 + 2 d).
  int raw_dim() const { return components_ * (1 + 2 * dim()); }
  const Eigen::VectorXd& min_sigma() const { return min_sigma_; }
  double LogDensityBound() const;

  // Where each piece of the output lives: logit c, mean (c, i), log-scale t (c, i).
  int logit_row(int c) const { return c; }
  int mean_row(int c, int i) const { return components_ + c * dim() + i; }
  int scale_row(int c, int i) const { return components_ * (1 + dim()) + c * dim() + i; }
  // The output y for given weights (C, positive), means and scales (d x C, scales above the floors).
  Eigen::VectorXd Pack(const Eigen::VectorXd& weights, const Eigen::MatrixXd& means, const Eigen::MatrixXd& sigma) const;

  // Component c's term log w_c + sum_i log N(a_i; mu_ci, sigma_ci^2) for every c, into
  // terms[C]; also sigma_ci and r_ci = (a_i - mu_ci) / sigma_ci (index c d + i) where not
  // null. The one statement of the mixture's arithmetic: every evaluation below reads it.
  template <typename T>
  void ComponentTerms(const T* y, const T* action, T* terms, T* sigma = nullptr, T* whitened = nullptr) const;

  // log p(action) given one output y; T may be ceres::Jet (derivatives through y and action).
  template <typename T>
  T LogDensity(const T* y, const T* action) const;
  // The mixture's mean sum_c w_c mu_c: its point prediction.
  template <typename T>
  void Mean(const T* y, T* mean) const;

  // The same for one sample per column, in double.
  Eigen::VectorXd LogDensityBlock(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                  const Eigen::Ref<const Eigen::MatrixXd>& actions) const;
  Eigen::MatrixXd MeanBlock(const Eigen::Ref<const Eigen::MatrixXd>& y) const;
  // Each component's share of the density at each column's action (C x N): the
  // posterior over components, expectation maximisation's E step.
  Eigen::MatrixXd Responsibilities(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                   const Eigen::Ref<const Eigen::MatrixXd>& actions) const;
  // -log p per column, and d(-log p) / dy (raw_dim x N) into *gradient: training's
  // maximum-likelihood step.
  Eigen::VectorXd NegativeLogDensityAndGradient(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                                const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                                Eigen::MatrixXd* gradient) const;

 private:
  // log sum_k exp(x_k) of n values, shifted by their maximum.
  template <typename T>
  static T LogSumExp(const T* x, int n);

  int components_ = 0;
  Eigen::VectorXd min_sigma_;
};

template <typename T>
T MixtureHead::LogSumExp(const T* x, int n) {
  using std::exp;
  using std::log;
  T top = x[0];
  for (int k = 1; k < n; ++k) {
    if (x[k] > top) top = x[k];
  }
  T sum(0.0);
  for (int k = 0; k < n; ++k) sum += exp(x[k] - top);
  return top + log(sum);
}

template <typename T>
void MixtureHead::ComponentTerms(const T* y, const T* action, T* terms, T* sigma, T* whitened) const {
  using std::exp;
  using std::log;
  const int d = dim();
  const T log_partition = LogSumExp(y, components_);  // the logits lead y (logit_row(c) == c)
  for (int c = 0; c < components_; ++c) {
    T term = y[logit_row(c)] - log_partition - T(0.5 * d * std::log(2.0 * std::numbers::pi));
    for (int i = 0; i < d; ++i) {
      const T s = T(min_sigma_[i]) + exp(y[scale_row(c, i)]);  // sigma = floor + exp(t)
      const T r = (action[i] - y[mean_row(c, i)]) / s;
      term += T(-0.5) * r * r - log(s);
      if (sigma != nullptr) sigma[c * d + i] = s;
      if (whitened != nullptr) whitened[c * d + i] = r;
    }
    terms[c] = term;
  }
}

template <typename T>
T MixtureHead::LogDensity(const T* y, const T* action) const {
  std::vector<T> terms(components_);
  ComponentTerms(y, action, terms.data());
  return LogSumExp(terms.data(), components_);
}

template <typename T>
void MixtureHead::Mean(const T* y, T* mean) const {
  using std::exp;
  const T log_partition = LogSumExp(y, components_);
  for (int i = 0; i < dim(); ++i) mean[i] = T(0.0);
  for (int c = 0; c < components_; ++c) {
    const T weight = exp(y[logit_row(c)] - log_partition);
    for (int i = 0; i < dim(); ++i) mean[i] += weight * y[mean_row(c, i)];
  }
}

}  // namespace hpn::densities

#endif  // HPN_DENSITIES_MIXTURE_HEAD_H_
