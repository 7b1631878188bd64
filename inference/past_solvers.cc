#include "hpn/inference/past_solvers.h"

#include <ceres/ceres.h>

#include <cmath>

#include "cost_functions.h"
#include "hpn/inference/factors.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

nlohmann::json SolveSummary::ToJson() const {
  return {{"converged", converged},
          {"initial_cost", initial_cost},
          {"final_cost", final_cost},
          {"iterations", iterations},
          {"message", message}};
}

namespace {

using internal::ActionOnlyCost;
using internal::DynamicCost;
using internal::StateActionCost;
using internal::StatePriorCost;

SolveSummary Solve(ceres::Problem& problem, const PastSolverOptions& options) {
  ceres::Solver::Options solver;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return {summary.termination_type == ceres::CONVERGENCE, summary.initial_cost,
          summary.final_cost, static_cast<int>(summary.iterations.size()), summary.message};
}

void CheckVector(const char* function, const char* name, const Eigen::VectorXd& v, int size) {
  hpn::internal::CheckSizeMatch(function, name, v.size(), "the model's dimension", size);
  hpn::internal::CheckAllFinite(function, name, v);
}

}  // namespace

SolvedPast SolveInverseDynamics(const models::DynamicsModel& dynamics, const Eigen::VectorXd& state,
                                const Eigen::VectorXd& next_state,
                                const Eigen::VectorXd& initial_action,
                                const PastSolverOptions& options) {
  constexpr const char* kFunction = "SolveInverseDynamics";
  CheckVector(kFunction, "state", state, dynamics.state_dim());
  CheckVector(kFunction, "next_state", next_state, dynamics.state_dim());
  CheckVector(kFunction, "initial_action", initial_action, dynamics.action_dim());
  using Factor = PhysicsFactor<models::DynamicsModel>;
  SolvedPast out{state, initial_action, {}};
  ceres::Problem problem;
  problem.AddResidualBlock(
      DynamicCost(new ActionOnlyCost<Factor>{Factor(dynamics, next_state, dynamics.noise().sigma()), state},
                  {dynamics.action_dim()}, dynamics.state_dim()),
      nullptr, out.action.data());
  out.summary = Solve(problem, options);
  return out;
}

SolvedPast SolveMapPast(const models::DynamicsModel& dynamics, const models::HabitModel* habit,
                        int operator_id, const Eigen::VectorXd& next_state,
                        const Eigen::VectorXd& command, const Eigen::VectorXd& reference_state,
                        const Eigen::VectorXd& initial_state, const Eigen::VectorXd& initial_action,
                        const PastSolverOptions& options) {
  constexpr const char* kFunction = "SolveMapPast";
  CheckVector(kFunction, "next_state", next_state, dynamics.state_dim());
  CheckVector(kFunction, "reference_state", reference_state, dynamics.state_dim());
  CheckVector(kFunction, "initial_state", initial_state, dynamics.state_dim());
  CheckVector(kFunction, "initial_action", initial_action, dynamics.action_dim());
  if (habit != nullptr) CheckVector(kFunction, "command", command, habit->command_dim());
  hpn::internal::CheckNonNegative(kFunction, "lambda", options.lambda);
  hpn::internal::CheckPositive(kFunction, "prior_sigma", options.prior_sigma);
  const int dz = dynamics.state_dim(), da = dynamics.action_dim();
  using Physics = PhysicsFactor<models::DynamicsModel>;
  using Habit = HabitFactor<OperatorHabit>;

  SolvedPast out{initial_state, initial_action, {}};
  ceres::Problem problem;
  problem.AddResidualBlock(
      DynamicCost(new StateActionCost<Physics>{Physics(dynamics, next_state, dynamics.noise().sigma())},
                  {dz, da}, dz),
      nullptr, out.state.data(), out.action.data());
  if (habit != nullptr && options.lambda > 0.0) {
    const OperatorHabit operator_habit(*habit, operator_id);
    // lambda scales the habit log-likelihood, i.e. its whitened residual by sqrt(lambda).
    const Eigen::VectorXd habit_sigma = operator_habit.sigma() / std::sqrt(options.lambda);
    problem.AddResidualBlock(
        DynamicCost(new StateActionCost<Habit>{Habit(operator_habit, command, habit_sigma)}, {dz, da}, da),
        nullptr, out.state.data(), out.action.data());
  }
  problem.AddResidualBlock(
      DynamicCost(new StatePriorCost{reference_state, options.prior_sigma}, {dz}, dz), nullptr,
      out.state.data());
  out.summary = Solve(problem, options);
  return out;
}

}  // namespace hpn::inference
