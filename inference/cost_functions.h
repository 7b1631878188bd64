// Private: Ceres cost functions over the factors of factors.h, shared by the Ceres
// (past_solvers.cc) and Ipopt (constrained_solvers.cc) problems. The dynamic autodiff
// interface takes block sizes at run time, so any state and action dimension works.
#ifndef HPN_INFERENCE_COST_FUNCTIONS_H_
#define HPN_INFERENCE_COST_FUNCTIONS_H_

#include <ceres/ceres.h>

#include <vector>

#include <Eigen/Core>

namespace hpn::inference::internal {

inline constexpr int kJetStride = 8;  // Jet lanes per pass of DynamicAutoDiffCostFunction

// A two-block factor (state, action) seen through Ceres' dynamic interface.
template <typename Factor>
struct StateActionCost {
  Factor factor;
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    return factor(blocks[0], blocks[1], residual);
  }
};

// The same factor with the state held at a fixed value: only the action is free.
template <typename Factor>
struct ActionOnlyCost {
  Factor factor;
  Eigen::VectorXd state;
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    std::vector<T> z(state.size());
    for (int i = 0; i < state.size(); ++i) z[i] = T(state[i]);
    return factor(z.data(), blocks[0], residual);
  }
};

// The state prior's whitened residual (z - z_ref) / sigma.
struct StatePriorCost {
  Eigen::VectorXd reference;
  double sigma;
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    for (int i = 0; i < reference.size(); ++i) residual[i] = (blocks[0][i] - reference[i]) / sigma;
    return true;
  }
};

// Takes ownership of functor; the caller owns the returned cost function.
template <typename Functor>
ceres::CostFunction* DynamicCost(Functor* functor, const std::vector<int>& blocks, int residuals) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<Functor, kJetStride>(functor);
  for (int b : blocks) cost->AddParameterBlock(b);
  cost->SetNumResiduals(residuals);
  return cost;
}

}  // namespace hpn::inference::internal

#endif  // HPN_INFERENCE_COST_FUNCTIONS_H_
