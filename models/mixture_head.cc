#include "hpn/models/mixture_head.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

namespace {

double LogTwoPi() { return std::log(2.0 * std::numbers::pi); }

// log sum_c exp(x_c) of every column of x (C x N), shifted by the column's maximum.
Eigen::RowVectorXd LogPartition(const Eigen::ArrayXXd& logits) {
  const Eigen::RowVectorXd max_logit = logits.colwise().maxCoeff().matrix();
  return max_logit.array() + (logits.rowwise() - max_logit.array()).exp().colwise().sum().log();
}

}  // namespace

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

double MixtureHead::LogDensityBound() const { return -0.5 * dim() * LogTwoPi() - min_sigma_.array().log().sum(); }

namespace {

// Per component c and column: sigma, r = (a - mu) / sigma (d x N each) and the component's
// log term log w_c + log N(a; mu_c, sigma_c) (row c of *terms).
struct ComponentPieces {
  std::vector<Eigen::ArrayXXd> sigma, whitened;
  Eigen::ArrayXXd terms, weights;  // C x N
};

ComponentPieces Pieces(const MixtureHead& head, const Eigen::Ref<const Eigen::MatrixXd>& y,
                              const Eigen::Ref<const Eigen::MatrixXd>& actions) {
  const int num = head.components(), d = head.dim();
  hpn::internal::CheckSizeMatch("MixtureHead", "the network output's rows", y.rows(), "raw_dim()", head.raw_dim());
  hpn::internal::CheckSizeMatch("MixtureHead", "actions.rows()", actions.rows(), "dim()", d);
  hpn::internal::CheckSizeMatch("MixtureHead", "actions.cols()", actions.cols(), "the outputs' columns", y.cols());
  ComponentPieces p;
  const Eigen::ArrayXXd logits = y.topRows(num).array();
  const Eigen::RowVectorXd log_partition = LogPartition(logits);
  p.weights = (logits.rowwise() - log_partition.array()).exp();
  p.terms.resize(num, y.cols());
  for (int c = 0; c < num; ++c) {
    const auto mu = y.middleRows(num + c * d, d).array();
    p.sigma.push_back(y.middleRows(num * (1 + d) + c * d, d).array().exp().colwise() + head.min_sigma().array());
    p.whitened.push_back((actions.array() - mu) / p.sigma.back());
    p.terms.row(c) = logits.row(c) - log_partition.array() - 0.5 * d * LogTwoPi() +
                     (-0.5 * p.whitened.back().square() - p.sigma.back().log()).colwise().sum();
  }
  return p;
}

}  // namespace

Eigen::VectorXd MixtureHead::LogDensityBlock(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                             const Eigen::Ref<const Eigen::MatrixXd>& actions) const {
  return LogPartition(Pieces(*this, y, actions).terms).transpose();
}

Eigen::MatrixXd MixtureHead::Responsibilities(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                              const Eigen::Ref<const Eigen::MatrixXd>& actions) const {
  const ComponentPieces p = Pieces(*this, y, actions);
  return (p.terms.rowwise() - LogPartition(p.terms).array()).exp().matrix();
}

Eigen::MatrixXd MixtureHead::MeanBlock(const Eigen::Ref<const Eigen::MatrixXd>& y) const {
  hpn::internal::CheckSizeMatch("MixtureHead::MeanBlock", "the network output's rows", y.rows(), "raw_dim()",
                                raw_dim());
  const int d = dim();
  const Eigen::ArrayXXd logits = y.topRows(components_).array();
  const Eigen::ArrayXXd weights = (logits.rowwise() - LogPartition(logits).array()).exp();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(d, y.cols());
  for (int c = 0; c < components_; ++c) {
    mean.array() += y.middleRows(mean_row(c, 0), d).array().rowwise() * weights.row(c);
  }
  return mean;
}

Eigen::VectorXd MixtureHead::NegativeLogDensityAndGradient(const Eigen::Ref<const Eigen::MatrixXd>& y,
                                                           const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                                           Eigen::MatrixXd* gradient) const {
  const ComponentPieces p = Pieces(*this, y, actions);
  const Eigen::RowVectorXd log_density = LogPartition(p.terms);
  const Eigen::ArrayXXd responsibility = (p.terms.rowwise() - log_density.array()).exp();  // as Responsibilities
  const int d = dim();
  gradient->resize(raw_dim(), y.cols());
  gradient->topRows(components_) = (p.weights - responsibility).matrix();  // d(-log p)/d logit_c = w_c - r_c
  for (int c = 0; c < components_; ++c) {
    const Eigen::ArrayXXd& sigma = p.sigma[c];
    const Eigen::ArrayXXd& r = p.whitened[c];
    // d(-log p)/d mu = -r_c (a - mu) / sigma^2; d(-log p)/d sigma = -r_c ((a - mu)^2 / sigma^3 - 1 / sigma),
    // and d sigma / d t = exp(t) = sigma - min_sigma.
    gradient->middleRows(mean_row(c, 0), d) = ((-r / sigma).rowwise() * responsibility.row(c)).matrix();
    gradient->middleRows(scale_row(c, 0), d) =
        ((-(r.square() - 1.0) * (sigma.colwise() - min_sigma_.array()) / sigma).rowwise() * responsibility.row(c))
            .matrix();
  }
  return -log_density.transpose();
}

}  // namespace hpn::models
