#include "hpn/inference/factors.h"

#include <ceres/cost_function.h>

namespace hpn::inference {

namespace {

// 1/2 |S_f^{-1/2} (f(z, a) - z')|^2 with f's Jacobian from its block predictor.
class AnalyticPhysicsCost final : public ceres::CostFunction {
 public:
  explicit AnalyticPhysicsCost(const PhysicsFactor& factor)
      : factor_(factor), predictor_(factor.dynamics().MakeBlockPredictor<double>()) {
    mutable_parameter_block_sizes()->push_back(factor.state_dim());
    mutable_parameter_block_sizes()->push_back(factor.action_dim());
    set_num_residuals(factor.num_residuals());
  }

  bool has_jacobian() const { return predictor_->has_jacobian(); }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int dz = factor_.state_dim(), da = factor_.action_dim();
    const Eigen::Map<const Eigen::MatrixXd> z(parameters[0], dz, 1), a(parameters[1], da, 1);
    // With the state held constant Ceres asks for the action block only: half the passes.
    const bool action_only = jacobians != nullptr && jacobians[0] == nullptr;
    if (jacobians == nullptr) {
      prediction_ = predictor_->Predict(z, a);
    } else if (!predictor_->PredictWithJacobian(z, a, &prediction_, &jacobian_, action_only)) {
      return false;
    }
    Eigen::Map<Eigen::VectorXd> w(residuals, dz);
    w = prediction_.col(0) - factor_.next_state();  // the factor's raw residual
    factor_.noise().Whiten(w.data(), w.data());
    if (jacobians == nullptr) return w.allFinite();
    // Column j of jacobian_ is d f / d input j; whitening is linear, so whiten it too.
    // Ceres wants each block row-major: J_b[i * size_b + j] = d w_i / d x_j.
    for (int block = 0; block < 2; ++block) {
      if (jacobians[block] == nullptr) continue;
      const int first = block == 0 || action_only ? 0 : dz, size = block == 0 ? dz : da;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(jacobians[block], dz, size);
      for (int j = 0; j < size; ++j) {
        Eigen::VectorXd column = jacobian_.col(first + j);
        factor_.noise().Whiten(column.data(), column.data());
        out.col(j) = column;
      }
    }
    return w.allFinite();
  }

 private:
  PhysicsFactor factor_;
  std::unique_ptr<densities::BlockPredictor<double>> predictor_;
  // Buffers: a problem is solved on one thread (PastSolverOptions), so Evaluate may reuse them.
  mutable Eigen::MatrixXd prediction_, jacobian_;
};

struct StatePriorFunctor {
  StatePriorFactor factor;
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    return factor(blocks[0], static_cast<const T*>(nullptr), residual);
  }
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeCostFunction(const PhysicsFactor& factor) {
  auto analytic = std::make_unique<AnalyticPhysicsCost>(factor);
  if (analytic->has_jacobian()) return analytic;
  return MakeCostFunction<PhysicsFactor>(factor);  // autodiff through the user's f
}

std::unique_ptr<ceres::CostFunction> MakeCostFunction(const StatePriorFactor& factor) {
  auto cost = std::make_unique<ceres::DynamicAutoDiffCostFunction<StatePriorFunctor, kJetStride>>(
      new StatePriorFunctor{factor});
  cost->AddParameterBlock(factor.state_dim());
  cost->SetNumResiduals(factor.num_residuals());
  return cost;
}

}  // namespace hpn::inference
