// SolveInverseDynamicsBatch: a_i = argmin_a 1/2 |S_f^{-1/2} (f(z_i, a) - z'_i)|^2 for many i.
//
// Levenberg-Marquardt per target with Ceres' damping rules, two things changed for speed:
//   * every evaluation of f (and of its Jacobian) runs for all targets still running as
//     one batch, so the network passes are GEMMs rather than matrix-vector products;
//   * the Jacobian (7 forward-mode passes, most of an iteration's cost) is kept from step
//     to step while the model still predicts the decrease well (gain >= 1/2), and
//     recomputed after a poor or rejected step. The residual is always exact, so a target
//     whose residual vanishes is solved whatever Jacobian led there; the tolerances that
//     read the Jacobian (gradient, function, step) stop a target only with a fresh one.
// Inverse dynamics is square (dim a = dim z) and the aims are reachable in the common
// case, which is where reuse pays: one Jacobian, then a few one-pass steps.
// Targets are solved in blocks of kBlock, and every network pass is padded to kBlock
// columns: the buffers then keep one size, stay in cache and are never reallocated (a
// fresh buffer costs a page fault per 4 KiB, which at these sizes rivals the arithmetic).
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "hpn/inference/past_solvers.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

// As Ceres' defaults: damping mu = 1 / trust-region radius (initial radius 1e4, minimum
// 1e-32), the diagonal of J'J floored at 1e-6, and a step kept if it achieves at least
// 1e-3 of the decrease the model predicts.
constexpr double kInitialDamping = 1e-4;
constexpr double kMaxDamping = 1e32;
constexpr double kMinDiagonal = 1e-6;
constexpr double kMinGain = 1e-3;
constexpr double kReuseGain = 0.5;  // keep the Jacobian after a step at least this good
constexpr Eigen::Index kBlock = 32;

struct Target {
  Eigen::VectorXd residual;  // whitened, at the current action
  Eigen::MatrixXd jacobian;  // whitened d residual / d action
  bool exact = false;        // the Jacobian was taken at the current action
  bool refresh = true;       // take a new Jacobian before the next step
  double cost = 0.0;
  double damping = kInitialDamping;
  int rejections = 0;
};

}  // namespace

std::vector<SolvedPast> SolveInverseDynamicsBatch(DynamicsView dynamics, const Eigen::MatrixXd& states,
                                                  const Eigen::MatrixXd& next_states,
                                                  const Eigen::MatrixXd& initial_actions,
                                                  const PastSolverOptions& options) {
  constexpr const char* kFunction = "SolveInverseDynamicsBatch";
  options.Validate();
  const int dz = dynamics.state_dim(), da = dynamics.action_dim();
  const Eigen::Index n = states.cols();
  hpn::internal::CheckSizeMatch(kFunction, "states.rows()", states.rows(), "state_dim()", dz);
  hpn::internal::CheckSizeMatch(kFunction, "next_states.rows()", next_states.rows(), "state_dim()", dz);
  hpn::internal::CheckSizeMatch(kFunction, "initial_actions.rows()", initial_actions.rows(), "action_dim()", da);
  hpn::internal::CheckSizeMatch(kFunction, "next_states.cols()", next_states.cols(), "states.cols()", n);
  hpn::internal::CheckSizeMatch(kFunction, "initial_actions.cols()", initial_actions.cols(), "states.cols()", n);
  hpn::internal::CheckAllFinite(kFunction, "states", states);
  hpn::internal::CheckAllFinite(kFunction, "next_states", next_states);
  hpn::internal::CheckAllFinite(kFunction, "initial_actions", initial_actions);
  std::vector<SolvedPast> out(n);
  if (n == 0) return out;

  std::unique_ptr<densities::BlockPredictor<double>> f = dynamics.MakeBlockPredictor<double>();
  if (!f->has_jacobian()) {  // a user's dynamics without a Jacobian: Ceres with Jets, one by one
    for (Eigen::Index i = 0; i < n; ++i) {
      PastProblem problem(dynamics, next_states.col(i));
      problem.FixState(states.col(i));
      out[i] = SolvePast(problem, states.col(i), initial_actions.col(i), options);
    }
    return out;
  }
  const densities::DiagonalGaussian& noise = dynamics.noise();
  Eigen::MatrixXd actions = initial_actions;
  std::vector<Target> targets(n);
  Eigen::MatrixXd prediction, jacobian, z, a, trial, steps(da, kBlock);
  // The columns of `from`, padded to kBlock with copies of the first.
  auto gather = [](const std::vector<Eigen::Index>& columns, const Eigen::MatrixXd& from, Eigen::MatrixXd* to) {
    to->resize(from.rows(), kBlock);
    for (Eigen::Index c = 0; c < kBlock; ++c) {
      to->col(c) = from.col(columns[c < static_cast<Eigen::Index>(columns.size()) ? c : 0]);
    }
  };
  // The physics factor's whitened residual of column c of a prediction against target i.
  auto whitened = [&](const Eigen::MatrixXd& predicted, Eigen::Index c, Eigen::Index i) {
    Eigen::VectorXd w = predicted.col(c) - next_states.col(i);
    noise.Whiten(w.data(), w.data());
    return w;
  };
  auto finish = [&](Eigen::Index i, SolveTermination termination, const char* message) {
    out[i].summary.termination = termination;
    out[i].summary.message = message;
  };

  for (Eigen::Index first = 0; first < n; first += kBlock) {
  std::vector<Eigen::Index> running;
  for (Eigen::Index i = first; i < std::min(first + kBlock, n); ++i) running.push_back(i);
  for (int iteration = 0; !running.empty(); ++iteration) {
    // Fresh Jacobians (and residuals) where asked for: all at the first iteration.
    std::vector<Eigen::Index> refresh;
    for (Eigen::Index i : running) {
      if (targets[i].refresh) refresh.push_back(i);
    }
    if (!refresh.empty()) {
      gather(refresh, states, &z);
      gather(refresh, actions, &a);
      f->PredictWithJacobian(z, a, &prediction, &jacobian, /*second_only=*/true);
      for (Eigen::Index c = 0; c < static_cast<Eigen::Index>(refresh.size()); ++c) {
        Target& t = targets[refresh[c]];
        t.residual = whitened(prediction, c, refresh[c]);
        t.cost = 0.5 * t.residual.squaredNorm();
        t.jacobian.resize(dz, da);
        for (int k = 0; k < da; ++k) {
          t.jacobian.col(k) = jacobian.col(k * kBlock + c);
          noise.Whiten(t.jacobian.col(k).data(), t.jacobian.col(k).data());
        }
        t.exact = true;
        t.refresh = false;
        if (iteration == 0) out[refresh[c]].summary.initial_cost = t.cost;
      }
    }
    // One LM step per running target; some stop here.
    std::vector<Eigen::Index> stepping;
    std::vector<double> predicted;
    for (Eigen::Index i : running) {
      Target& t = targets[i];
      const Eigen::VectorXd gradient = t.jacobian.transpose() * t.residual;
      if (t.cost <= options.cost_tolerance) {
        finish(i, SolveTermination::kConvergence, "Cost tolerance reached.");
        continue;
      }
      if (t.exact && gradient.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) {
        finish(i, SolveTermination::kConvergence, "Gradient tolerance reached.");
        continue;
      }
      if (out[i].summary.iterations >= options.max_iterations) {
        finish(i, SolveTermination::kNoConvergence, "Maximum number of iterations reached.");
        continue;
      }
      const Eigen::MatrixXd jtj = t.jacobian.transpose() * t.jacobian;
      Eigen::MatrixXd normal = jtj;
      normal.diagonal() += t.damping * jtj.diagonal().cwiseMax(kMinDiagonal);
      const Eigen::Index c = static_cast<Eigen::Index>(stepping.size());
      steps.col(c) = normal.ldlt().solve(-gradient);
      // The decrease the Gauss-Newton model predicts for this step.
      predicted.push_back(-gradient.dot(steps.col(c)) - 0.5 * steps.col(c).dot(jtj * steps.col(c)));
      stepping.push_back(i);
    }
    if (stepping.empty()) break;
    gather(stepping, states, &z);
    gather(stepping, actions, &trial);
    trial.leftCols(static_cast<Eigen::Index>(stepping.size())) += steps.leftCols(static_cast<Eigen::Index>(stepping.size()));
    const Eigen::MatrixXd& proposed = f->Predict(z, trial);
    std::vector<Eigen::Index> next_running;
    for (size_t c = 0; c < stepping.size(); ++c) {
      const Eigen::Index i = stepping[c];
      Target& t = targets[i];
      SolvedPast& result = out[i];
      result.summary.iterations += 1;
      const Eigen::VectorXd r = whitened(proposed, static_cast<Eigen::Index>(c), i);
      const double new_cost = 0.5 * r.squaredNorm();
      const double decrease = t.cost - new_cost;
      const double gain = predicted[c] > 0.0 ? decrease / predicted[c] : -1.0;
      if (std::isfinite(new_cost) && decrease > 0.0 && gain > kMinGain) {
        const bool from_exact = t.exact;
        const double step_norm = steps.col(static_cast<Eigen::Index>(c)).norm();
        actions.col(i) = trial.col(static_cast<Eigen::Index>(c));
        // Broyden's secant update keeps the reused Jacobian consistent with the step just
        // taken: J <- J + (dr - J da) da' / |da|^2 (rank one, no network pass).
        const Eigen::VectorXd delta = steps.col(static_cast<Eigen::Index>(c));
        t.jacobian += (r - t.residual - t.jacobian * delta) * delta.transpose() / delta.squaredNorm();
        t.residual = r;
        t.cost = new_cost;
        // Widen the trust region as Ceres does, by how well the model predicted.
        t.damping *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
        t.rejections = 0;
        t.exact = false;
        t.refresh = gain < kReuseGain;  // a well-predicted step keeps its Jacobian
        if (from_exact) {  // the tolerances that read the Jacobian apply to its own step only
          if (decrease <= options.function_tolerance * (t.cost + decrease)) {
            finish(i, SolveTermination::kConvergence, "Function tolerance reached.");
            continue;
          }
          if (step_norm <= options.parameter_tolerance * (actions.col(i).norm() + options.parameter_tolerance)) {
            finish(i, SolveTermination::kConvergence, "Parameter tolerance reached.");
            continue;
          }
        }
      } else if (!t.exact) {
        t.refresh = true;  // a poor step from a reused Jacobian: take a fresh one and try again
      } else {
        // Rejected with an exact Jacobian: shrink the region, faster with each rejection in a row.
        t.damping *= 2.0 * static_cast<double>(1 << std::min(++t.rejections, 20));
        if (t.damping > kMaxDamping) {
          finish(i, SolveTermination::kConvergence, "Minimum trust region radius reached.");
          continue;
        }
      }
      next_running.push_back(i);
    }
    running = std::move(next_running);
  }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    out[i].state = states.col(i);
    out[i].action = actions.col(i);
    out[i].summary.final_cost = targets[i].cost;
  }
  return out;
}

}  // namespace hpn::inference
