#include "hpn/inference/posterior.h"

#include <cmath>
#include <limits>
#include <string>

#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

void CheckLogValues(const char* function, const Eigen::VectorXd& x) {
  if (x.size() == 0) {
    internal::ThrowInvalidArgument(function, "the candidate set is empty.");
  }
  for (int i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || x[i] == std::numeric_limits<double>::infinity()) {
      internal::ThrowDomainError(function, "log value [" + std::to_string(i) + "] is " +
                                               internal::FormatValue(x[i]) +
                                               ", but must be finite or -inf.");
    }
  }
}

double LogSumExpChecked(const Eigen::VectorXd& x) {
  const double max = x.maxCoeff();
  if (max == -std::numeric_limits<double>::infinity()) return max;
  return max + std::log((x.array() - max).exp().sum());
}

}  // namespace

double LogSumExp(const Eigen::VectorXd& x) {
  CheckLogValues("LogSumExp", x);
  return LogSumExpChecked(x);
}

Posterior Posterior::FromLogJoint(const Eigen::VectorXd& log_joint) {
  constexpr const char* kFunction = "Posterior::FromLogJoint";
  CheckLogValues(kFunction, log_joint);
  Posterior p;
  p.log_normalizer_ = LogSumExpChecked(log_joint);
  if (p.log_normalizer_ == -std::numeric_limits<double>::infinity()) {
    internal::ThrowDomainError(kFunction,
                               "every candidate has log joint -inf, so no posterior exists.");
  }
  p.log_probabilities_ = log_joint.array() - p.log_normalizer_;
  return p;
}

double Posterior::Mass(int candidate) const {
  internal::CheckInRange("Posterior::Mass", "candidate", candidate, 0, size() - 1);
  return std::exp(log_probabilities_[candidate]);
}

int Posterior::Argmax() const {
  Eigen::Index best = 0;
  log_probabilities_.maxCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace hpn::inference
