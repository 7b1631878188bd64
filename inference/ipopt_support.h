// Private: what hpn's two Ipopt problems (the habit-likely past, operator assignment)
// share -- a TNLP that records its solution, and one way to run Ipopt quietly and read
// its outcome into a SolveSummary.
#ifndef HPN_INFERENCE_IPOPT_SUPPORT_H_
#define HPN_INFERENCE_IPOPT_SUPPORT_H_

#include <IpTNLP.hpp>

#include <vector>

#include "hpn/inference/past_solvers.h"

namespace hpn::inference::internal {

// Ipopt's value for an infinite bound (|bound| >= 1e19 means none).
inline constexpr double kIpoptInfinity = 2e19;

// What finalize_solution hands back, for the caller to read after OptimizeTNLP.
struct IpoptOutcome {
  std::vector<double> x;
  Ipopt::SolverReturn status = Ipopt::UNASSIGNED;
  double objective = 0.0;
};

class RecordingNlp : public Ipopt::TNLP {
 public:
  explicit RecordingNlp(IpoptOutcome* outcome) : outcome_(outcome) {}
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number objective, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    outcome_->status = status;
    outcome_->x.assign(x, x + n);
    outcome_->objective = objective;
  }

 private:
  IpoptOutcome* outcome_;
};

struct IpoptRun {
  int max_iterations = 200;
  double tolerance = 1e-8;
  double constraint_tolerance = 1e-4;
  bool limited_memory = false;  // L-BFGS instead of the TNLP's exact Hessian
};

// Runs Ipopt silently; the summary's final cost is the objective at the solution.
SolveSummary RunIpopt(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, const IpoptOutcome& outcome, const IpoptRun& run);

}  // namespace hpn::inference::internal

#endif  // HPN_INFERENCE_IPOPT_SUPPORT_H_
