// hpn/models/mixture_head.h: a mixture of C diagonal Gaussians read off a network's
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
//   hpn::models::MixtureHead head(3, min_sigma);
//   double l = head.LogDensity(y.data(), action.data());
#ifndef HPN_MODELS_MIXTURE_HEAD_H_
#define HPN_MODELS_MIXTURE_HEAD_H_

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

namespace hpn::models {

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
  int logit_row(int c) const { return c; }
  int mean_row(int c, int i) const { return components_ + c * dim() + i; }
  int scale_row(int c, int i) const { return components_ * (1 + dim()) + c * dim() + i; }

  int components_ = 0;
  Eigen::VectorXd min_sigma_;
};

template <typename T>
T MixtureHead::LogDensity(const T* y, const T* action) const {
  using std::exp;
  using std::log;
  const int d = dim();
  T max_logit = y[logit_row(0)];
  for (int c = 1; c < components_; ++c) {
    if (y[logit_row(c)] > max_logit) max_logit = y[logit_row(c)];
  }
  T sum_exp(0.0);
  for (int c = 0; c < components_; ++c) sum_exp += exp(y[logit_row(c)] - max_logit);
  const T log_partition = max_logit + log(sum_exp);
  std::vector<T> terms(components_);
  for (int c = 0; c < components_; ++c) {
    T term = y[logit_row(c)] - log_partition - T(0.5 * d * std::log(2.0 * std::numbers::pi));
    for (int i = 0; i < d; ++i) {
      const T sigma = T(min_sigma_[i]) + exp(y[scale_row(c, i)]);
      const T r = (action[i] - y[mean_row(c, i)]) / sigma;
      term += T(-0.5) * r * r - log(sigma);
    }
    terms[c] = term;
  }
  T max_term = terms[0];
  for (int c = 1; c < components_; ++c) {
    if (terms[c] > max_term) max_term = terms[c];
  }
  T total(0.0);
  for (const T& term : terms) total += exp(term - max_term);
  return max_term + log(total);
}

template <typename T>
void MixtureHead::Mean(const T* y, T* mean) const {
  using std::exp;
  T max_logit = y[logit_row(0)];
  for (int c = 1; c < components_; ++c) {
    if (y[logit_row(c)] > max_logit) max_logit = y[logit_row(c)];
  }
  T sum_exp(0.0);
  for (int i = 0; i < dim(); ++i) mean[i] = T(0.0);
  for (int c = 0; c < components_; ++c) {
    const T weight = exp(y[logit_row(c)] - max_logit);
    sum_exp += weight;
    for (int i = 0; i < dim(); ++i) mean[i] += weight * y[mean_row(c, i)];
  }
  for (int i = 0; i < dim(); ++i) mean[i] /= sum_exp;
}

}  // namespace hpn::models

#endif  // HPN_MODELS_MIXTURE_HEAD_H_
