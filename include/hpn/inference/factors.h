// hpn/inference/factors.h: the factors of docs/method.md §2 and the two ways hpn reads one.
//
//   physics_factor.h      l_phys = log N(z'; f(z, a), S_f)      r = f(z, a) - z'
//   habit_factor.h        l_hab  = log p(a | z, u, k)           r = a - g_k(z, u) (Gaussian habits)
//   state_prior_factor.h  l_prior = log N(z; z_ref, sigma^2)    r = z - z_ref (or a learned log p(z))
//
// A factor's whitened residual w = S^{-1/2} r (habit_factor.h says what a non-Gaussian
// habit gives instead) is what Ceres minimises (1/2 |w|^2, through
// MakeCostFunction) and what the log-likelihood reads (-|w|^2 / 2 + log_normalizer()),
// so the MAP past and the posterior cannot disagree about the model. A prior weight
// lambda scales the log-likelihood (ceres::ScaledLoss in a problem), never the sigmas.
//
//   hpn::inference::PhysicsFactor phys(f, next_state);
//   double l = hpn::inference::LogLikelihood(phys, state.data(), action.data());
//   problem.AddResidualBlock(hpn::inference::MakeCostFunction(phys).release(), nullptr,
//                            state.data(), action.data());
#ifndef HPN_INFERENCE_FACTORS_H_
#define HPN_INFERENCE_FACTORS_H_

#include <ceres/dynamic_autodiff_cost_function.h>

#include <limits>
#include <memory>
#include <vector>

#include "hpn/inference/habit_factor.h"
#include "hpn/inference/physics_factor.h"
#include "hpn/inference/state_prior_factor.h"

namespace hpn::inference {

// l = -|w|^2 / 2 + log_normalizer() at (state, action); -inf where the factor is undefined.
template <typename Factor>
double LogLikelihood(const Factor& factor, const double* state, const double* action) {
  std::vector<double> w(factor.num_residuals());
  if (!factor(state, action, w.data())) return -std::numeric_limits<double>::infinity();
  double mahalanobis2 = 0.0;
  for (double v : w) mahalanobis2 += v * v;
  return -0.5 * mahalanobis2 + factor.log_normalizer();
}

namespace internal {

// A factor over the parameter blocks (state, action) as Ceres' dynamic autodiff sees it.
template <typename Factor>
struct StateActionFunctor {
  Factor factor;
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    return factor(blocks[0], blocks[1], residual);
  }
};

}  // namespace internal

// A Ceres cost 1/2 |w|^2 over the parameter blocks (state, action), by autodiff. The
// caller owns the result until a ceres::Problem takes it.
template <typename Factor>
std::unique_ptr<ceres::CostFunction> MakeCostFunction(const Factor& factor) {
  auto cost = std::make_unique<ceres::DynamicAutoDiffCostFunction<internal::StateActionFunctor<Factor>, kJetStride>>(
      new internal::StateActionFunctor<Factor>{factor});
  cost->AddParameterBlock(factor.state_dim());
  cost->AddParameterBlock(factor.action_dim());
  cost->SetNumResiduals(factor.num_residuals());
  return cost;
}

// The physics factor with f's analytic Jacobian where f offers one (hpn's models do: a
// forward-mode pass through the folded network), by autodiff otherwise.
std::unique_ptr<ceres::CostFunction> MakeCostFunction(const PhysicsFactor& factor);

// The state prior over the state block alone.
std::unique_ptr<ceres::CostFunction> MakeCostFunction(const StatePriorFactor& factor);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_FACTORS_H_
