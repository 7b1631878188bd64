// hpn/ode/cvode_integrator.h: batched ODE integration of a velocity field with
// SUNDIALS CVODES (docs/method.md §5).
//
//   dx/dt = v(x, t)          for a batch x (d x N, one particle per column) as one system
//   d/dt [x, l] = [v, tr dv/dx]   integrated from t = 1 down to 0 for the exact density:
//   log p1(x1) = log p0(x0) + l(0),   l(1) = 0      (since d log p_t / dt = -tr dv/dx)
//
// Methods: Adams with a fixed-point nonlinear solver (the default, non-stiff flows) or
// BDF with a matrix-free GMRES linear solver. The summary reports steps, right-hand-side
// evaluations (NFE) and failures; a solve that fails (e.g. CV_TOO_MUCH_WORK) is a
// result, not an exception. Every SUNDIALS handle is owned RAII; an exception thrown by
// the field is caught in the callback and rethrown once CVode has returned.
//
//   hpn::ode::CvodeIntegrator ode({hpn::ode::OdeMethod::kAdams, 1e-6, 1e-8});
//   auto summary = ode.Integrate(field, &x, 0.0, 1.0);
#ifndef HPN_ODE_CVODE_INTEGRATOR_H_
#define HPN_ODE_CVODE_INTEGRATOR_H_

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/internal/json_fields.h"

namespace hpn::ode {

enum class OdeMethod { kAdams, kBdf };
HPN_ENUM_NAMES(OdeMethod, ParseOdeMethod, "method", {OdeMethod::kAdams, "adams"}, {OdeMethod::kBdf, "bdf"})

struct OdeOptions {
  OdeMethod method = OdeMethod::kAdams;
  double rtol = 1e-6;
  double atol = 1e-8;
  long max_steps = 100000;

  void Validate() const;
};

struct OdeSummary {
  bool success = false;
  int flag = 0;                   // CVode's return flag
  std::string message;            // CVodeGetReturnFlagName
  long steps = 0;
  long rhs_evaluations = 0;       // NFE
  long error_test_failures = 0;
  long nonlinear_failures = 0;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"success", &OdeSummary::success}, JsonField{"flag", &OdeSummary::flag},
                      JsonField{"message", &OdeSummary::message}, JsonField{"steps", &OdeSummary::steps},
                      JsonField{"nfe", &OdeSummary::rhs_evaluations},
                      JsonField{"error_test_failures", &OdeSummary::error_test_failures},
                      JsonField{"nonlinear_failures", &OdeSummary::nonlinear_failures}};
  }
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(*this); }
};

// v(x, t) for a batch: x is d x N, write d x N into v.
using OdeField =
    std::function<void(double t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> v)>;
// The same, plus tr(dv/dx) of every particle into trace (N).
using OdeFieldWithTrace =
    std::function<void(double t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> v,
                       Eigen::Ref<Eigen::VectorXd> trace)>;

class CvodeIntegrator {
 public:
  // Throws std::domain_error / std::invalid_argument for bad options.
  explicit CvodeIntegrator(OdeOptions options = {});

  // Integrates x from t0 to t1 in place. With output_times (strictly between t0 and t1,
  // in the direction of integration) and snapshots, *snapshots gets x at each of them
  // (e.g. trajectories to plot). Throws std::domain_error on a non-finite x,
  // std::invalid_argument for output times out of order, rethrows what the field threw,
  // std::runtime_error if SUNDIALS cannot be set up.
  OdeSummary Integrate(const OdeField& field, Eigen::MatrixXd* x, double t0, double t1,
                       const std::vector<double>& output_times = {},
                       std::vector<Eigen::MatrixXd>* snapshots = nullptr) const;

  // log p1(x1) for each column of x1, given log p0 (e.g. the standard normal's).
  // On return *x0 (if not null) holds the particles at t = 0.
  OdeSummary LogDensity(const OdeFieldWithTrace& field, const Eigen::MatrixXd& x1,
                        const std::function<double(const Eigen::VectorXd&)>& log_p0,
                        Eigen::VectorXd* log_p1, Eigen::MatrixXd* x0 = nullptr) const;

 private:
  OdeOptions options_;
};

}  // namespace hpn::ode

#endif  // HPN_ODE_CVODE_INTEGRATOR_H_
