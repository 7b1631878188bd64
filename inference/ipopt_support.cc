#include "ipopt_support.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

namespace hpn::inference::internal {

namespace {

const char* StatusName(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS: return "Solve_Succeeded";
    case Ipopt::MAXITER_EXCEEDED: return "Maximum_Iterations_Exceeded";
    case Ipopt::CPUTIME_EXCEEDED: return "Maximum_CpuTime_Exceeded";
    case Ipopt::STOP_AT_TINY_STEP: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "Solved_To_Acceptable_Level";
    case Ipopt::FEASIBLE_POINT_FOUND: return "Feasible_Point_Found";
    case Ipopt::LOCAL_INFEASIBILITY: return "Infeasible_Problem_Detected";
    case Ipopt::USER_REQUESTED_STOP: return "User_Requested_Stop";
    case Ipopt::DIVERGING_ITERATES: return "Diverging_Iterates";
    case Ipopt::RESTORATION_FAILURE: return "Restoration_Failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "Error_In_Step_Computation";
    case Ipopt::INVALID_NUMBER_DETECTED: return "Invalid_Number_Detected";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::INVALID_OPTION: return "Invalid_Option";
    case Ipopt::OUT_OF_MEMORY: return "Insufficient_Memory";
    case Ipopt::INTERNAL_ERROR: return "Internal_Error";
    case Ipopt::UNASSIGNED: return "Unassigned";
  }
  return "Unknown";
}

SolveTermination FromIpopt(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return SolveTermination::kConvergence;
    case Ipopt::MAXITER_EXCEEDED:
    case Ipopt::CPUTIME_EXCEEDED:
    case Ipopt::STOP_AT_TINY_STEP:
    case Ipopt::FEASIBLE_POINT_FOUND: return SolveTermination::kNoConvergence;
    default: return SolveTermination::kFailure;
  }
}

}  // namespace

SolveSummary RunIpopt(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, const IpoptOutcome& outcome, const IpoptRun& run) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("max_iter", run.max_iterations);
  app->Options()->SetNumericValue("tol", run.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", run.constraint_tolerance);
  if (run.limited_memory) app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  // Keep iterates strictly inside the bounds (the entropy's log needs W > 0).
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  SolveSummary summary;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    summary.message = "Initialization_Failed";
    return summary;
  }
  app->OptimizeTNLP(nlp);
  summary.termination = FromIpopt(outcome.status);
  summary.message = StatusName(outcome.status);
  summary.final_cost = outcome.objective;
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  summary.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  return summary;
}

}  // namespace hpn::inference::internal
