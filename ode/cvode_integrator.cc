#include "hpn/ode/cvode_integrator.h"

#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <exception>

#include "hpn/internal/check.h"
#include "sundials_handles.h"

namespace hpn::ode {

void OdeOptions::Validate() const {
  hpn::internal::CheckPositive("OdeOptions", "rtol", rtol);
  hpn::internal::CheckPositive("OdeOptions", "atol", atol);
  hpn::internal::CheckPositive("OdeOptions", "max_steps", max_steps);
}

namespace {

// What the right-hand side callback needs; it stores the first exception it sees.
struct RhsData {
  std::function<void(double, const double*, double*)> rhs;
  std::exception_ptr error;
};

int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<RhsData*>(user_data);
  try {
    data->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  } catch (...) {
    if (!data->error) data->error = std::current_exception();
    return -1;  // unrecoverable: CVode stops and returns
  }
}

// Integrates y (size n) from t0 to t1 with the options' method, handing y to `snapshot`
// at each of output_times on the way.
OdeSummary Solve(const OdeOptions& options, RhsData* data, double* y_values, int64_t n, double t0,
                 double t1, const std::vector<double>& output_times = {},
                 const std::function<void(const double*)>& snapshot = nullptr) {
  using namespace internal;
  const Context context = MakeContext();
  const Vector y(N_VNew_Serial(n, context.get()));
  if (!y) throw std::runtime_error("N_VNew_Serial failed.");
  std::copy(y_values, y_values + n, N_VGetArrayPointer(y.get()));
  const CvodeMemory memory(CVodeCreate(options.method == OdeMethod::kAdams ? CV_ADAMS : CV_BDF, context.get()));
  if (!memory) throw std::runtime_error("CVodeCreate failed.");
  HPN_CVODE_CALL(CVodeInit(memory.get(), Rhs, t0, y.get()));
  HPN_CVODE_CALL(CVodeSStolerances(memory.get(), options.rtol, options.atol));
  HPN_CVODE_CALL(CVodeSetUserData(memory.get(), data));
  // Failures come back in the summary; SUNDIALS' own printing would go to stderr.
  HPN_CVODE_CALL(CVodeSetErrHandlerFn(memory.get(), [](int, const char*, const char*, char*, void*) {}, nullptr));
  HPN_CVODE_CALL(CVodeSetMaxNumSteps(memory.get(), options.max_steps));
  HPN_CVODE_CALL(CVodeSetStopTime(memory.get(), t1));
  NonlinearSolver fixed_point;
  LinearSolver gmres;
  if (options.method == OdeMethod::kAdams) {
    fixed_point.reset(SUNNonlinSol_FixedPoint(y.get(), 0, context.get()));
    HPN_CVODE_CALL(CVodeSetNonlinearSolver(memory.get(), fixed_point.get()));
  } else {
    gmres.reset(SUNLinSol_SPGMR(y.get(), SUN_PREC_NONE, 0, context.get()));
    HPN_CVODE_CALL(CVodeSetLinearSolver(memory.get(), gmres.get(), nullptr));
  }
  sunrealtype t = t0;
  int flag = 0;
  for (double t_out : output_times) {
    flag = CVode(memory.get(), t_out, y.get(), &t, CV_NORMAL);
    if (data->error) std::rethrow_exception(data->error);
    if (flag < 0) break;
    snapshot(N_VGetArrayPointer(y.get()));
  }
  if (flag >= 0) flag = CVode(memory.get(), t1, y.get(), &t, CV_NORMAL);
  if (data->error) std::rethrow_exception(data->error);
  OdeSummary summary;
  summary.flag = flag;
  summary.success = flag >= 0;
  summary.message = internal::FlagName(flag);
  CVodeGetNumSteps(memory.get(), &summary.steps);
  CVodeGetNumRhsEvals(memory.get(), &summary.rhs_evaluations);
  CVodeGetNumErrTestFails(memory.get(), &summary.error_test_failures);
  CVodeGetNumNonlinSolvConvFails(memory.get(), &summary.nonlinear_failures);
  std::copy(N_VGetArrayPointer(y.get()), N_VGetArrayPointer(y.get()) + n, y_values);
  return summary;
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(OdeOptions options) : options_(options) { options_.Validate(); }

OdeSummary CvodeIntegrator::Integrate(const OdeField& field, Eigen::MatrixXd* x, double t0, double t1,
                                      const std::vector<double>& output_times,
                                      std::vector<Eigen::MatrixXd>* snapshots) const {
  constexpr const char* kFunction = "CvodeIntegrator::Integrate";
  hpn::internal::CheckAllFinite(kFunction, "x", *x);
  const double direction = t1 >= t0 ? 1.0 : -1.0;
  double previous = t0;
  for (double t : output_times) {
    if (!((t - previous) * direction > 0.0 && (t1 - t) * direction > 0.0)) {
      hpn::internal::ThrowInvalidArgument(kFunction, "output time " + hpn::internal::FormatValue(t) +
                                                         " is not strictly between the previous time and t1.");
    }
    previous = t;
  }
  if (!output_times.empty() && snapshots == nullptr) {
    hpn::internal::ThrowInvalidArgument(kFunction, "output_times needs somewhere to put the snapshots.");
  }
  if (snapshots != nullptr) snapshots->clear();
  const int64_t d = x->rows(), n = x->cols();
  RhsData data;
  data.rhs = [&](double t, const double* y, double* ydot) {
    const Eigen::Map<const Eigen::MatrixXd> xs(y, d, n);
    Eigen::Map<Eigen::MatrixXd> vs(ydot, d, n);
    field(t, xs, vs);
  };
  const auto snapshot = [&](const double* y) {
    snapshots->push_back(Eigen::Map<const Eigen::MatrixXd>(y, d, n));
  };
  return Solve(options_, &data, x->data(), d * n, t0, t1, output_times, snapshot);
}

OdeSummary CvodeIntegrator::LogDensity(const OdeFieldWithTrace& field, const Eigen::MatrixXd& x1,
                                       const std::function<double(const Eigen::VectorXd&)>& log_p0,
                                       Eigen::VectorXd* log_p1, Eigen::MatrixXd* x0) const {
  hpn::internal::CheckAllFinite("CvodeIntegrator::LogDensity", "x1", x1);
  const int64_t d = x1.rows(), n = x1.cols();
  // State: the particles (d x n, column-major), then l (n).
  Eigen::VectorXd y(d * n + n);
  y.head(d * n) = Eigen::Map<const Eigen::VectorXd>(x1.data(), d * n);
  y.tail(n).setZero();
  RhsData data;
  data.rhs = [&](double t, const double* state, double* ydot) {
    const Eigen::Map<const Eigen::MatrixXd> xs(state, d, n);
    Eigen::Map<Eigen::MatrixXd> vs(ydot, d, n);
    Eigen::Map<Eigen::VectorXd> trace(ydot + d * n, n);
    field(t, xs, vs, trace);  // dl/dt = tr dv/dx
  };
  const OdeSummary summary = Solve(options_, &data, y.data(), d * n + n, 1.0, 0.0);
  const Eigen::Map<const Eigen::MatrixXd> start(y.data(), d, n);
  log_p1->resize(n);
  for (int64_t i = 0; i < n; ++i) (*log_p1)[i] = log_p0(start.col(i)) + y[d * n + i];
  if (x0 != nullptr) *x0 = start;
  return summary;
}

}  // namespace hpn::ode
