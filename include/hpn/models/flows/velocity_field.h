// hpn/models/flows/velocity_field.h: a flow's velocity field v(x, t | c) (docs/method.md §5).
//
// An MLP on the concatenated input [x; t; c] with d outputs, where x is the flow's state
// (d), t in [0, 1] the flow time and c an optional condition (e.g. (z, a) for a physics
// flow, already in the flow's normalised units). Three ways to evaluate:
//   * Evaluate<T>(x, t, c, v): one sample; with T = ceres::Jet the Jacobian dv/dx comes
//     out of the same code (the tests check the batched trace against it);
//   * EvaluateBatch: every column of x at one time, GEMM-shaped (sampling);
//   * EvaluateBatchWithTrace: the same plus tr dv/dx per column, exactly (d forward-mode
//     tangent passes) or by Hutchinson's estimator u' (dv/dx) u with fixed probes u.
//
//   hpn::models::VelocityField v({2, 0, {64, 64, 64}, hpn::models::Activation::kSelu}, rng);
#ifndef HPN_MODELS_VELOCITY_FIELD_H_
#define HPN_MODELS_VELOCITY_FIELD_H_

#include <random>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/models/networks/mlp.h"

namespace hpn::models {

struct VelocityFieldSpec {
  int state_dim = 2;                    // d
  int condition_dim = 0;                // dim c; 0 for an unconditional flow
  std::vector<int> hidden = {64, 64, 64};
  Activation activation = Activation::kSelu;

  MlpSpec ToMlpSpec() const;            // {d + 1 + dim c, hidden..., d}
  // Throws std::domain_error for a state_dim below 1 or a negative condition_dim,
  // std::invalid_argument for a hidden width below 1.
  void Validate() const;
  nlohmann::json ToJson() const;
};

class VelocityField {
 public:
  // Buffers of batched evaluation; reuse one across calls.
  struct Workspace {
    MlpWorkspace<double> mlp;
    Eigen::MatrixXd inputs, tangents, output_tangents;
  };

  VelocityField() = default;
  VelocityField(const VelocityFieldSpec& spec, std::mt19937_64& rng);
  // A field with the given network (whose shape must match the spec).
  VelocityField(const VelocityFieldSpec& spec, Mlp<double> network);

  const VelocityFieldSpec& spec() const { return spec_; }
  int state_dim() const { return spec_.state_dim; }
  int condition_dim() const { return spec_.condition_dim; }
  const Mlp<double>& network() const { return network_; }
  Mlp<double>& mutable_network() { return network_; }

  // One sample: v(x, t | c); c has condition_dim entries (may be null when 0).
  template <typename T>
  void Evaluate(const T* x, double t, const double* c, T* v) const {
    std::vector<T> input(network_.input_dim());
    for (int i = 0; i < spec_.state_dim; ++i) input[i] = x[i];
    input[spec_.state_dim] = T(t);
    for (int i = 0; i < spec_.condition_dim; ++i) input[spec_.state_dim + 1 + i] = T(c[i]);
    network_.Forward(input.data(), v);
  }

  // [x; t; c] for a batch with one time per column (training); c may have 0 rows when
  // the field is unconditional.
  void FillInputs(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::RowVectorXd>& t,
                  const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::MatrixXd* inputs) const;

  // v for every column of x (d x N) at time t, into v (d x N).
  void EvaluateBatch(double t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                     const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> v,
                     Workspace* workspace) const;

  // v and tr dv/dx of every column. probes == nullptr: the exact trace; otherwise
  // Hutchinson's u' (dv/dx) u with u = the probe columns (d x N, e.g. Rademacher),
  // unbiased when E[u u'] = I.
  void EvaluateBatchWithTrace(double t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                              const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> v,
                              Eigen::Ref<Eigen::VectorXd> trace, Workspace* workspace,
                              const Eigen::MatrixXd* probes = nullptr) const;

 private:
  void CheckBatch(const char* function, const Eigen::Ref<const Eigen::MatrixXd>& x,
                  const Eigen::Ref<const Eigen::MatrixXd>& c) const;

  VelocityFieldSpec spec_;
  Mlp<double> network_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_VELOCITY_FIELD_H_
