// Private: move-only owners of the SUNDIALS handles CvodeIntegrator uses, and the one
// checker every SUNDIALS call goes through.
#ifndef HPN_ODE_SUNDIALS_HANDLES_H_
#define HPN_ODE_SUNDIALS_HANDLES_H_

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

namespace hpn::ode::internal {

// CVODE's name of a return flag. CVodeGetReturnFlagName mallocs the string it returns,
// and the caller frees it.
inline std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "unknown flag";
  std::free(name);
  return out;
}

// Throws std::runtime_error naming the call and CVODE's flag when a setup call fails.
#define HPN_CVODE_CALL(call)                                                                 \
  do {                                                                                       \
    const int hpn_flag_ = (call);                                                            \
    if (hpn_flag_ < 0) {                                                                     \
      throw std::runtime_error(std::string(#call) + " failed: " +                            \
                               ::hpn::ode::internal::FlagName(hpn_flag_));             \
    }                                                                                        \
  } while (0)

struct ContextDeleter {
  void operator()(_SUNContext* c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(_generic_SUNNonlinearSolver* s) const { SUNNonlinSolFree(s); }
};

using Context = std::unique_ptr<_SUNContext, ContextDeleter>;
using Vector = std::unique_ptr<_generic_N_Vector, VectorDeleter>;
using CvodeMemory = std::unique_ptr<void, CvodeDeleter>;
using LinearSolver = std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter>;
using NonlinearSolver = std::unique_ptr<_generic_SUNNonlinearSolver, NonlinearSolverDeleter>;

inline Context MakeContext() {
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0) throw std::runtime_error("SUNContext_Create failed.");
  return Context(context);
}

}  // namespace hpn::ode::internal

#endif  // HPN_ODE_SUNDIALS_HANDLES_H_
