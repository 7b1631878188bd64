// SolvePastWithIpopt: the most habit-likely past inside the physics-feasible set.
//
//   x = [z; a],   min  1/2 (lambda |w_hab|^2 + |w_prior|^2)   s.t.  |w_phys|^2 <= chi2_{d, p},  x in bounds
//
// Gradients come from the factors' Ceres cost functions (f's analytic Jacobian, Jets for
// the habit); the Hessian is Ipopt's L-BFGS. No exception crosses into Ipopt: every
// callback catches and returns false.
#include <ceres/cost_function.h>

#include <cmath>
#include <memory>

#include "hpn/inference/factors.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/internal/check.h"
#include "ipopt_support.h"

namespace hpn::inference {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class FeasiblePastNlp : public internal::RecordingNlp {
 public:
  FeasiblePastNlp(const PastProblem& problem, Eigen::VectorXd start, internal::IpoptOutcome* outcome)
      : RecordingNlp(outcome),
        physics_(MakeCostFunction(problem.physics())),
        habit_(MakeCostFunction(*problem.habit())),
        lambda_(problem.lambda()),
        dz_(problem.state_dim()),
        da_(problem.action_dim()),
        lower_(problem.LowerBounds()),
        upper_(problem.UpperBounds()),
        start_(std::move(start)),
        radius2_(problem.feasible_set()->radius2()) {
    if (problem.state_prior()) prior_ = MakeCostFunction(*problem.state_prior());
  }

  // The objective at x, for the summary's initial cost.
  double Objective(const double* x) const {
    double hab = 0.0, pri = 0.0;
    Squared(*habit_, x, &hab, nullptr);
    if (prior_) Squared(*prior_, x, &pri, nullptr);
    return 0.5 * (lambda_ * hab + pri);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = dz_ + da_;
    m = 1;
    nnz_jac_g = n;
    nnz_h_lag = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::max(lower_[i], -internal::kIpoptInfinity);
      x_u[i] = std::min(upper_[i], internal::kIpoptInfinity);
    }
    g_l[0] = -internal::kIpoptInfinity;
    g_u[0] = radius2_;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = start_[i];
    }
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    try {
      f = Objective(x);
      return std::isfinite(f);
    } catch (...) {
      return false;
    }
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    try {
      std::vector<double> g_hab(n, 0.0), g_pri(n, 0.0);
      double unused;
      if (!Squared(*habit_, x, &unused, g_hab.data())) return false;
      if (prior_ && !Squared(*prior_, x, &unused, g_pri.data())) return false;
      for (Index i = 0; i < n; ++i) grad[i] = 0.5 * (lambda_ * g_hab[i] + g_pri[i]);
      return true;
    } catch (...) {
      return false;
    }
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    try {
      return Squared(*physics_, x, &g[0], nullptr) && std::isfinite(g[0]);
    } catch (...) {
      return false;
    }
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    try {
      if (values == nullptr) {
        for (Index i = 0; i < n; ++i) {
          rows[i] = 0;
          cols[i] = i;
        }
        return true;
      }
      double unused;
      return Squared(*physics_, x, &unused, values);
    } catch (...) {
      return false;
    }
  }

 private:
  // |w|^2 of a cost over the leading blocks of x (state, or state and action) and, if
  // gradient is not null, d|w|^2/dx into it (zeros for a block the cost does not read).
  bool Squared(const ceres::CostFunction& cost, const Number* x, double* value, double* gradient) const {
    const int residuals = cost.num_residuals();
    const bool reads_action = cost.parameter_block_sizes().size() == 2;
    std::vector<double> r(residuals), jz(residuals * dz_), ja(residuals * da_);
    const double* parameters[] = {x, x + dz_};
    double* jacobians[] = {jz.data(), ja.data()};
    if (!cost.Evaluate(parameters, r.data(), gradient ? jacobians : nullptr)) return false;
    *value = 0.0;
    for (double v : r) *value += v * v;
    if (gradient) {
      for (int j = 0; j < dz_ + da_; ++j) gradient[j] = 0.0;
      for (int i = 0; i < residuals; ++i) {
        for (int j = 0; j < dz_; ++j) gradient[j] += 2.0 * r[i] * jz[i * dz_ + j];
        if (reads_action) {
          for (int j = 0; j < da_; ++j) gradient[dz_ + j] += 2.0 * r[i] * ja[i * da_ + j];
        }
      }
    }
    return true;
  }

  std::unique_ptr<ceres::CostFunction> physics_, habit_, prior_;
  double lambda_;
  int dz_, da_;
  Eigen::VectorXd lower_, upper_, start_;
  double radius2_;
};

}  // namespace

void IpoptPastOptions::Validate() const {
  hpn::internal::CheckPositive("IpoptPastOptions", "max_iterations", max_iterations);
  hpn::internal::CheckPositive("IpoptPastOptions", "tolerance", tolerance);
  hpn::internal::CheckPositive("IpoptPastOptions", "constraint_tolerance", constraint_tolerance);
}

nlohmann::json IpoptPastOptions::ToJson() const {
  return {{"max_iterations", max_iterations}, {"tolerance", tolerance}, {"constraint_tolerance", constraint_tolerance}};
}

SolvedPast SolvePastWithIpopt(const PastProblem& problem, const Eigen::VectorXd& initial_state,
                              const Eigen::VectorXd& initial_action, const IpoptPastOptions& options) {
  constexpr const char* kFunction = "SolvePastWithIpopt";
  options.Validate();
  if (!problem.habit() || !problem.feasible_set()) {
    hpn::internal::ThrowInvalidArgument(kFunction,
                                        "the problem needs a habit term and a feasible set (the habit-likely past "
                                        "inside F); solve other pasts with SolvePast.");
  }
  if (problem.fixed_state()) hpn::internal::ThrowInvalidArgument(kFunction, "a fixed state is not supported here.");
  const int dz = problem.state_dim(), da = problem.action_dim();
  hpn::internal::CheckSizeMatch(kFunction, "initial_state", initial_state.size(), "state_dim()", dz);
  hpn::internal::CheckSizeMatch(kFunction, "initial_action", initial_action.size(), "action_dim()", da);
  hpn::internal::CheckAllFinite(kFunction, "initial_state", initial_state);
  hpn::internal::CheckAllFinite(kFunction, "initial_action", initial_action);
  Eigen::VectorXd start(dz + da);
  start << initial_state, initial_action;
  start = start.cwiseMax(problem.LowerBounds()).cwiseMin(problem.UpperBounds());  // start inside the bounds

  internal::IpoptOutcome outcome;
  auto* nlp_object = new FeasiblePastNlp(problem, start, &outcome);
  const double initial_cost = nlp_object->Objective(start.data());
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = nlp_object;
  SolvedPast out;
  out.summary = internal::RunIpopt(nlp, outcome, {options.max_iterations, options.tolerance,
                                                  options.constraint_tolerance, /*limited_memory=*/true});
  out.summary.initial_cost = initial_cost;
  if (outcome.x.empty()) outcome.x.assign(start.data(), start.data() + start.size());
  out.state = Eigen::Map<const Eigen::VectorXd>(outcome.x.data(), dz);
  out.action = Eigen::Map<const Eigen::VectorXd>(outcome.x.data() + dz, da);
  return out;
}

}  // namespace hpn::inference
