#include "hpn/densities/mixture_head.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::densities {

MixtureHead::MixtureHead(int components, Eigen::VectorXd min_sigma)
    : components_(components), min_sigma_(std::move(min_sigma)) {
  hpn::internal::CheckPositive("MixtureHead", "components", components);
  hpn::internal::CheckPositive("MixtureHead", "min_sigma's size", static_cast<int>(min_sigma_.size()));
  for (int i = 0; i < min_sigma_.size(); ++i) {
    if (!std::isfinite(min_sigma_[i]) || min_sigma_[i] <= 0.0) {
      hpn::internal::ThrowDomainError("MixtureHead", "min_sigma[" + std::to_string(i) + "]",
                                      "is " + hpn::internal::FormatValue(min_sigma_[i]) +
                                          ", but must be positive and finite.");
    }
  }
}

double MixtureHead::LogDensityBound() const {
  return -0.5 * dim() * std::log(2.0 * std::numbers::pi) - min_sigma_.array().log().sum();
}

Eigen::VectorXd MixtureHead::Pack(const Eigen::VectorXd& weights, const Eigen::MatrixXd& means,
                                  const Eigen::MatrixXd& sigma) const {
  constexpr const char* kFunction = "MixtureHead::Pack";
  hpn::internal::CheckSizeMatch(kFunction, "weights", weights.size(), "components()", components_);
  hpn::internal::CheckSizeMatch(kFunction, "means.cols()", means.cols(), "components()", components_);
  hpn::internal::CheckSizeMatch(kFunction, "means.rows()", means.rows(), "dim()", dim());
  Eigen::VectorXd y(raw_dim());
  for (int c = 0; c < components_; ++c) {
    y[logit_row(c)] = std::log(weights[c]);
    for (int i = 0; i < dim(); ++i) {
      y[mean_row(c, i)] = means(i, c);
      // sigma = floor + exp(t): the excess over the floor, kept positive.
      y[scale_row(c, i)] = std::log(std::max(sigma(i, c) - min_sigma_[i], 1e-6 * min_sigma_[i]));
    }
  }
  return y;
}

namespace {

void CheckBlock(const MixtureHead& head, const Eigen::Ref<const Eigen::MatrixXd>& y,
                const Eigen::Ref<const Eigen::MatrixXd>& actions) {
  hpn::internal::CheckSizeMatch("MixtureHead", "the network output's rows", y.rows(), "raw_dim()", head.raw_dim());
  hpn::internal::CheckSizeMatch("MixtureHead", "actions.rows()", actions.rows(), "dim()", head.dim());
  hpn::internal::CheckSizeMatch("MixtureHead", "actions.cols()", actions.cols(), "the outputs' columns", y.cols());
}

}  // namespace

Eigen::VectorXd MixtureHead::LogDensityBlock(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                             const Eigen::Ref<const Eigen::MatrixXd>& actions) const {
  CheckBlock(*this, y, actions);
  Eigen::VectorXd out(y.cols());
  for (Eigen::Index j = 0; j < y.cols(); ++j) out[j] = LogDensity(y.col(j).data(), actions.col(j).data());
  return out;
}

Eigen::MatrixXd MixtureHead::MeanBlock(const Eigen::Ref<const Eigen::MatrixXd>& y) const {
  hpn::internal::CheckSizeMatch("MixtureHead::MeanBlock", "the network output's rows", y.rows(), "raw_dim()",
                                raw_dim());
  Eigen::MatrixXd mean(dim(), y.cols());
  for (Eigen::Index j = 0; j < y.cols(); ++j) Mean(y.col(j).data(), mean.col(j).data());
  return mean;
}

Eigen::MatrixXd MixtureHead::Responsibilities(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                              const Eigen::Ref<const Eigen::MatrixXd>& actions) const {
  CheckBlock(*this, y, actions);
  Eigen::MatrixXd out(components_, y.cols());
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    ComponentTerms(y.col(j).data(), actions.col(j).data(), out.col(j).data());
    out.col(j) = (out.col(j).array() - LogSumExp(out.col(j).data(), components_)).exp().matrix();
  }
  return out;
}

Eigen::VectorXd MixtureHead::NegativeLogDensityAndGradient(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                                           const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                                           Eigen::MatrixXd* gradient) const {
  CheckBlock(*this, y, actions);
  const int d = dim();
  gradient->resize(raw_dim(), y.cols());
  Eigen::VectorXd loss(y.cols()), terms(components_), sigma(components_ * d), whitened(components_ * d);
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    ComponentTerms(y.col(j).data(), actions.col(j).data(), terms.data(), sigma.data(), whitened.data());
    const double log_density = LogSumExp(terms.data(), components_);
    const double log_partition = LogSumExp(y.col(j).data(), components_);
    loss[j] = -log_density;
    for (int c = 0; c < components_; ++c) {
      const double responsibility = std::exp(terms[c] - log_density);  // component c's share at the action
      (*gradient)(logit_row(c), j) = std::exp(y(logit_row(c), j) - log_partition) - responsibility;  // w_c - r_c
      for (int i = 0; i < d; ++i) {
        const double s = sigma[c * d + i], r = whitened[c * d + i];
        // d(-log p)/d mu = -r_c (a - mu) / sigma^2; d(-log p)/d sigma = -r_c ((a - mu)^2 / sigma^3 - 1 / sigma),
        // and d sigma / d t = exp(t) = sigma - floor.
        (*gradient)(mean_row(c, i), j) = -responsibility * r / s;
        (*gradient)(scale_row(c, i), j) = -responsibility * (r * r - 1.0) * (s - min_sigma_[i]) / s;
      }
    }
  }
  return loss;
}

}  // namespace hpn::densities
