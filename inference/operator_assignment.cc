#include "hpn/inference/operator_assignment.h"

#include <cmath>
#include <numeric>

#include "hpn/internal/check.h"
#include "hpn/internal/json_matrix.h"
#include "hpn/models/flows/linear_assignment.h"
#include "ipopt_support.h"

namespace hpn::inference {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// x = W row-major (episode i, operator k at i * K + k).
class AssignmentNlp : public internal::RecordingNlp {
 public:
  AssignmentNlp(Eigen::MatrixXd log_likelihood, double tau, std::vector<double> counts,
                internal::IpoptOutcome* outcome)
      : RecordingNlp(outcome), l_(std::move(log_likelihood)), tau_(tau), counts_(std::move(counts)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(l_.size());
    m = static_cast<Index>(l_.rows() + counts_.size());
    nnz_jac_g = n * (counts_.empty() ? 1 : 2);
    nnz_h_lag = n;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 0.0;
      x_u[i] = 1.0;
    }
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = j < l_.rows() ? 1.0 : counts_[j - l_.rows()];
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    // W_ik = n_k / E meets both marginals; uniform when the counts are unknown.
    const Index k = static_cast<Index>(l_.cols());
    for (Index i = 0; i < n; ++i) {
      x[i] = counts_.empty() ? 1.0 / k : counts_[i % k] / static_cast<double>(l_.rows());
      x[i] = std::max(x[i], 1e-6);
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = 0.0;
    const Index k = static_cast<Index>(l_.cols());
    for (Index i = 0; i < n; ++i) {
      const double w = std::max(x[i], 1e-300);
      f += -w * l_(i / k, i % k) + tau_ * w * std::log(w);
    }
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Index k = static_cast<Index>(l_.cols());
    for (Index i = 0; i < n; ++i) {
      grad[i] = -l_(i / k, i % k) + tau_ * (std::log(std::max(x[i], 1e-300)) + 1.0);
    }
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const Index e = static_cast<Index>(l_.rows()), k = static_cast<Index>(l_.cols());
    for (Index j = 0; j < m; ++j) g[j] = 0.0;
    for (Index i = 0; i < e; ++i) {
      for (Index c = 0; c < k; ++c) {
        g[i] += x[i * k + c];
        if (!counts_.empty()) g[e + c] += x[i * k + c];
      }
    }
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    const Index e = static_cast<Index>(l_.rows()), k = static_cast<Index>(l_.cols());
    if (values == nullptr) {
      for (Index i = 0; i < n; ++i) {
        rows[i] = i / k;
        cols[i] = i;
        if (!counts_.empty()) {
          rows[n + i] = e + i % k;
          cols[n + i] = i;
        }
      }
    } else {
      for (Index i = 0; i < (counts_.empty() ? n : 2 * n); ++i) values[i] = 1.0;
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    for (Index i = 0; i < n; ++i) {
      if (values == nullptr) {
        rows[i] = cols[i] = i;
      } else {
        values[i] = obj_factor * tau_ / std::max(x[i], 1e-300);
      }
    }
    return true;
  }

 private:
  Eigen::MatrixXd l_;
  double tau_;
  std::vector<double> counts_;
};

}  // namespace

std::vector<int> BestLabelMatching(const std::vector<int>& labels, const std::vector<int>& truth, int num_labels) {
  hpn::internal::CheckSizeMatch("BestLabelMatching", "labels", labels.size(), "truth", truth.size());
  hpn::internal::CheckPositive("BestLabelMatching", "num_labels", num_labels);
  // Minus the agreements of label i with true label j: the cheapest assignment agrees most.
  models::RowMajorMatrixXd cost = models::RowMajorMatrixXd::Zero(num_labels, num_labels);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0 && labels[i] < num_labels && truth[i] >= 0 && truth[i] < num_labels) {
      cost(labels[i], truth[i]) -= 1.0;
    }
  }
  return models::SolveLinearAssignment(cost);
}

Assignment AssignOperators(const Eigen::MatrixXd& log_likelihood, const std::vector<int>& truth,
                           const AssignmentOptions& options) {
  constexpr const char* kFunction = "AssignOperators";
  const int e = static_cast<int>(log_likelihood.rows()), k = static_cast<int>(log_likelihood.cols());
  if (e == 0 || k == 0) hpn::internal::ThrowInvalidArgument(kFunction, "the likelihood matrix is empty.");
  hpn::internal::CheckAllFinite(kFunction, "log_likelihood", log_likelihood);
  hpn::internal::CheckPositive(kFunction, "tau", options.tau);
  if (!truth.empty()) hpn::internal::CheckSizeMatch(kFunction, "truth", truth.size(), "episodes", e);
  if (!options.known_counts.empty()) {
    hpn::internal::CheckSizeMatch(kFunction, "known_counts", options.known_counts.size(), "operators", k);
    const double total = std::accumulate(options.known_counts.begin(), options.known_counts.end(), 0.0);
    if (std::abs(total - e) > 1e-9) {
      hpn::internal::ThrowInvalidArgument(kFunction, "known_counts", "sum to " + hpn::internal::FormatValue(total) +
                                                                         ", but there are " + std::to_string(e) +
                                                                         " episodes.");
    }
  }
  // Subtracting each row's maximum changes the objective by a constant (rows sum to one)
  // and keeps the numbers small.
  const Eigen::MatrixXd centred = log_likelihood.colwise() - log_likelihood.rowwise().maxCoeff();
  internal::IpoptOutcome outcome;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new AssignmentNlp(centred, options.tau, options.known_counts, &outcome);
  Assignment out;
  internal::IpoptRun run;
  run.max_iterations = options.max_iterations;
  run.tolerance = options.tolerance;
  out.summary = internal::RunIpopt(nlp, outcome, run);
  out.weights = Eigen::MatrixXd::Constant(e, k, 1.0 / k);
  if (outcome.x.size() == static_cast<size_t>(e) * k) {
    for (int i = 0; i < e; ++i) {
      for (int c = 0; c < k; ++c) out.weights(i, c) = outcome.x[static_cast<size_t>(i) * k + c];
    }
  }
  for (int i = 0; i < e; ++i) {
    Eigen::Index best = 0;
    out.weights.row(i).maxCoeff(&best);
    out.hard.push_back(static_cast<int>(best));
  }
  out.matched = out.hard;
  if (!truth.empty()) {
    const std::vector<int> mapping = BestLabelMatching(out.hard, truth, k);
    int correct = 0;
    for (int i = 0; i < e; ++i) {
      out.matched[i] = mapping[out.hard[i]];
      correct += out.matched[i] == truth[i];
    }
    out.accuracy = static_cast<double>(correct) / e;
  }
  return out;
}

nlohmann::json Assignment::ToJson() const {
  return {{"weights", hpn::internal::MatrixToJsonRows(weights)},
          {"hard", hard},
          {"matched", matched},
          {"accuracy", accuracy},
          {"ipopt", summary.ToJson()}};
}

}  // namespace hpn::inference
