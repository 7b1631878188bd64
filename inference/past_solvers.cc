#include "hpn/inference/past_solvers.h"

#include <ceres/ceres.h>

#include <cmath>

#include "hpn/inference/factors.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

SolveTermination FromCeres(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS: return SolveTermination::kConvergence;
    case ceres::NO_CONVERGENCE: return SolveTermination::kNoConvergence;
    default: return SolveTermination::kFailure;
  }
}

void CheckStart(const char* function, const char* name, const Eigen::VectorXd& v, int size) {
  hpn::internal::CheckSizeMatch(function, name, v.size(), "the problem's dimension", size);
  hpn::internal::CheckAllFinite(function, name, v);
}

}  // namespace

nlohmann::json SolveSummary::ToJson() const {
  return {{"termination", ToString(termination)}, {"converged", converged()},       {"message", message},
          {"iterations", iterations},             {"initial_cost", initial_cost}, {"final_cost", final_cost}};
}

void PastSolverOptions::Validate() const {
  hpn::internal::CheckPositive("PastSolverOptions", "max_iterations", max_iterations);
  hpn::internal::CheckNonNegative("PastSolverOptions", "function_tolerance", function_tolerance);
  hpn::internal::CheckNonNegative("PastSolverOptions", "gradient_tolerance", gradient_tolerance);
  hpn::internal::CheckNonNegative("PastSolverOptions", "parameter_tolerance", parameter_tolerance);
  hpn::internal::CheckNonNegative("PastSolverOptions", "cost_tolerance", cost_tolerance);
}

nlohmann::json PastSolverOptions::ToJson() const {
  return {{"max_iterations", max_iterations},
          {"function_tolerance", function_tolerance},
          {"gradient_tolerance", gradient_tolerance},
          {"parameter_tolerance", parameter_tolerance},
          {"cost_tolerance", cost_tolerance}};
}

SolvedPast SolvePast(const PastProblem& problem, const Eigen::VectorXd& initial_state,
                     const Eigen::VectorXd& initial_action, const PastSolverOptions& options) {
  constexpr const char* kFunction = "SolvePast";
  options.Validate();
  if (problem.feasible_set()) {
    hpn::internal::ThrowInvalidArgument(
        kFunction, "the problem constrains the past to the feasible set, which Ceres cannot; use SolvePastWithIpopt.");
  }
  const int dz = problem.state_dim(), da = problem.action_dim();
  if (!problem.fixed_state()) CheckStart(kFunction, "initial_state", initial_state, dz);
  CheckStart(kFunction, "initial_action", initial_action, da);
  SolvedPast out{problem.fixed_state() ? *problem.fixed_state() : initial_state, initial_action, {}};
  double* z = out.state.data();
  double* a = out.action.data();

  ceres::Problem ceres_problem;
  ceres_problem.AddResidualBlock(MakeCostFunction(problem.physics()).release(), nullptr, z, a);
  if (problem.habit() && problem.lambda() > 0.0) {
    // lambda weighs the habit's log-likelihood: cost lambda/2 |w_hab|^2, sigmas untouched.
    ceres_problem.AddResidualBlock(MakeCostFunction(*problem.habit()).release(),
                                   new ceres::ScaledLoss(nullptr, problem.lambda(), ceres::TAKE_OWNERSHIP), z, a);
  }
  if (problem.state_prior()) ceres_problem.AddResidualBlock(MakeCostFunction(*problem.state_prior()).release(), nullptr, z);
  if (problem.fixed_state()) ceres_problem.SetParameterBlockConstant(z);
  const Eigen::VectorXd lower = problem.LowerBounds(), upper = problem.UpperBounds();
  for (int i = 0; i < dz + da; ++i) {
    if (i < dz && problem.fixed_state()) continue;
    double* block = i < dz ? z : a;
    const int index = i < dz ? i : i - dz;
    if (std::isfinite(lower[i])) ceres_problem.SetParameterLowerBound(block, index, lower[i]);
    if (std::isfinite(upper[i])) ceres_problem.SetParameterUpperBound(block, index, upper[i]);
  }

  ceres::Solver::Options solver;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.num_threads = 1;  // cost functions reuse their buffers (factors.cc)
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &ceres_problem, &summary);
  out.summary = {FromCeres(summary.termination_type), summary.message, static_cast<int>(summary.iterations.size()),
                 summary.initial_cost, summary.final_cost};
  return out;
}

}  // namespace hpn::inference
