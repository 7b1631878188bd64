// SolveInverseDynamicsBatch: a_i = argmin_a 1/2 |S_f^{-1/2} (f(z_i, a) - z'_i)|^2 for many i.
//
// Levenberg-Marquardt per target, as Ceres would run it on each (the same tolerances,
// damping mu on diag(J'J)), but every iteration evaluates f and its Jacobian for all
// targets still running as one batch, so the network passes are GEMMs rather than
// matrix-vector products. Targets converge, stall or run out of iterations on their own.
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

struct TargetState {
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

  std::unique_ptr<models::BlockPredictor<double>> f = dynamics.MakeBlockPredictor<double>();
  if (!f->has_jacobian()) {  // a user's dynamics without a Jacobian: Ceres with Jets, one by one
    for (Eigen::Index i = 0; i < n; ++i) {
      PastProblem problem(dynamics, next_states.col(i));
      problem.FixState(states.col(i));
      out[i] = SolvePast(problem, states.col(i), initial_actions.col(i), options);
    }
    return out;
  }
  const models::DiagonalGaussian& noise = dynamics.noise();
  Eigen::MatrixXd actions = initial_actions;
  std::vector<TargetState> targets(n);
  Eigen::MatrixXd prediction, jacobian, z, a, next, trial;
  std::vector<Eigen::Index> running(n);
  for (Eigen::Index i = 0; i < n; ++i) running[i] = i;
  Eigen::MatrixXd steps(da, n);
  auto gather = [&](const std::vector<Eigen::Index>& columns, const Eigen::MatrixXd& from, Eigen::MatrixXd* to) {
    to->resize(from.rows(), static_cast<Eigen::Index>(columns.size()));
    for (size_t c = 0; c < columns.size(); ++c) to->col(c) = from.col(columns[c]);
  };
  // The whitened residual of column c of a prediction against its target.
  auto whitened = [&](const Eigen::MatrixXd& predicted, Eigen::Index c, Eigen::Index target) {
    Eigen::VectorXd w = predicted.col(c) - next_states.col(target);  // the physics factor's residual
    noise.Whiten(w.data(), w.data());
    return w;
  };

  for (int iteration = 0; iteration <= options.max_iterations && !running.empty(); ++iteration) {
    gather(running, states, &z);
    gather(running, actions, &a);
    f->PredictWithJacobian(z, a, &prediction, &jacobian);
    const Eigen::Index m = static_cast<Eigen::Index>(running.size());
    // One LM step per running target, from its Jacobian with respect to the action.
    std::vector<char> stop(m, 0);
    std::vector<double> predicted(m, 0.0);
    for (Eigen::Index c = 0; c < m; ++c) {
      const Eigen::Index i = running[c];
      steps.col(c).setZero();
      const Eigen::VectorXd r = whitened(prediction, c, i);
      SolvedPast& result = out[i];
      if (iteration == 0) result.summary.initial_cost = targets[i].cost = 0.5 * r.squaredNorm();
      Eigen::MatrixXd j(dz, da);
      for (int k = 0; k < da; ++k) {
        j.col(k) = jacobian.col((dz + k) * m + c);
        noise.Whiten(j.col(k).data(), j.col(k).data());
      }
      const Eigen::VectorXd gradient = j.transpose() * r;
      if (gradient.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) {
        result.summary.termination = SolveTermination::kConvergence;
        result.summary.message = "Gradient tolerance reached.";
        stop[c] = 1;
        continue;
      }
      if (iteration == options.max_iterations) {
        result.summary.termination = SolveTermination::kNoConvergence;
        result.summary.message = "Maximum number of iterations reached.";
        stop[c] = 1;
        continue;
      }
      const Eigen::MatrixXd jtj = j.transpose() * j;
      Eigen::MatrixXd normal = jtj;
      normal.diagonal() += targets[i].damping * jtj.diagonal().cwiseMax(kMinDiagonal);
      steps.col(c) = normal.ldlt().solve(-gradient);
      // The decrease the Gauss-Newton model predicts for this step.
      predicted[c] = -gradient.dot(steps.col(c)) - 0.5 * steps.col(c).dot(jtj * steps.col(c));
    }
    // Evaluate the proposed actions of every target that is still stepping.
    gather(running, actions, &trial);
    trial.noalias() += steps.leftCols(m);
    const Eigen::MatrixXd& proposed = f->Predict(z, trial);
    std::vector<Eigen::Index> next_running;
    for (Eigen::Index c = 0; c < m; ++c) {
      const Eigen::Index i = running[c];
      if (stop[c]) continue;
      SolvedPast& result = out[i];
      TargetState& t = targets[i];
      result.summary.iterations = iteration + 1;
      const double new_cost = 0.5 * whitened(proposed, c, i).squaredNorm();
      const double decrease = t.cost - new_cost;
      const double gain = predicted[c] > 0.0 ? decrease / predicted[c] : -1.0;
      if (std::isfinite(new_cost) && decrease > 0.0 && gain > kMinGain) {
        // Accepted: widen the trust region as Ceres does, by how well the model predicted.
        const double step_norm = steps.col(c).norm();
        actions.col(i) = trial.col(c);
        t.cost = new_cost;
        t.damping *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
        t.rejections = 0;
        if (decrease <= options.function_tolerance * (t.cost + decrease)) {
          result.summary.termination = SolveTermination::kConvergence;
          result.summary.message = "Function tolerance reached.";
          continue;
        }
        if (step_norm <= options.parameter_tolerance * (actions.col(i).norm() + options.parameter_tolerance)) {
          result.summary.termination = SolveTermination::kConvergence;
          result.summary.message = "Parameter tolerance reached.";
          continue;
        }
      } else {
        // Rejected: shrink the region, faster with every rejection in a row.
        t.damping *= 2.0 * static_cast<double>(1 << std::min(++t.rejections, 20));
        if (t.damping > kMaxDamping) {
          result.summary.termination = SolveTermination::kConvergence;
          result.summary.message = "Minimum trust region radius reached.";
          continue;
        }
      }
      next_running.push_back(i);
    }
    running = std::move(next_running);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    out[i].state = states.col(i);
    out[i].action = actions.col(i);
    out[i].summary.final_cost = targets[i].cost;
  }
  return out;
}

}  // namespace hpn::inference
