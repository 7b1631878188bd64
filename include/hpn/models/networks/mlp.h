// hpn/models/networks/mlp.h: the multilayer perceptron every learnable model of hpn is built from.
//
// Layer l maps h_{l-1} (width n_{l-1}) to h_l = act(W_l h_{l-1} + b_l); the last layer
// is affine (no activation). All weights and biases live in one contiguous parameter
// vector -- per layer W_l (n_l x n_{l-1}, column-major), then b_l -- so Adam and Ceres
// see a single parameter block, and freezing a model is holding that block constant.
//
// Three ways to evaluate, one set of numbers:
//   * Forward(input, output): one sample, templated on T, so ceres::Jet inputs give
//     d output / d input (the model's own parameters stay plain Scalar);
//   * ForwardWithParameters(spec, params, input, output): one sample with the
//     parameters as T too, for autodiff with respect to the parameters;
//   * ForwardBatch / BackwardBatch: one sample per column, GEMM-shaped, with an
//     analytic backward pass (gradients of a loss with respect to parameters and
//     inputs) for training;
//   * TangentBatch: the forward-mode product J(x) u for a batch (the Jacobian-vector
//     product a flow's trace tr dv/dx is built from); JacobianBatch: whole columns of
//     J(x) for a batch (inverse dynamics' Gauss-Newton steps).
//
//   hpn::models::Mlp<double> f({{14, 256, 256, 7}, hpn::models::Activation::kTanh}, rng);
//   hpn::models::MlpWorkspace<double> ws;
//   f.ForwardBatch(inputs, &ws);                 // inputs: 14 x N
//   const Eigen::MatrixXd& out = ws.output();    // 7 x N
#ifndef HPN_MODELS_MLP_H_
#define HPN_MODELS_MLP_H_

#include <cmath>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hpn/internal/enum_names.h"

namespace hpn::models {

enum class Activation { kTanh, kRelu, kSilu, kSelu };

HPN_ENUM_NAMES(Activation, ParseActivation, "activation", {Activation::kTanh, "tanh"}, {Activation::kRelu, "relu"}, {Activation::kSilu, "silu"}, {Activation::kSelu, "selu"})

struct MlpSpec {
  std::vector<int> widths;   // input, hidden..., output; at least two entries
  Activation activation = Activation::kTanh;

  int input_dim() const { return widths.front(); }
  int output_dim() const { return widths.back(); }
  int num_layers() const { return static_cast<int>(widths.size()) - 1; }
  int num_parameters() const;
  // Offset of layer l's weights in the parameter vector; its bias follows them.
  int weight_offset(int layer) const;
  // Throws std::invalid_argument for fewer than two widths or a width below 1.
  void Validate() const;
};

namespace internal {

// SELU's constants (Klambauer et al. 2017), as PyTorch's nn.SELU.
inline constexpr double kSeluScale = 1.0507009873554804934193349852946;
inline constexpr double kSeluAlpha = 1.6732632423543772848170429916717;

template <typename T>
T Activate(Activation activation, const T& x) {
  using std::exp;
  using std::tanh;
  switch (activation) {
    case Activation::kTanh: return tanh(x);
    case Activation::kRelu: return x > T(0) ? x : T(0);
    case Activation::kSilu: return x / (T(1) + exp(-x));
    case Activation::kSelu: return x > T(0) ? T(kSeluScale) * x : T(kSeluScale * kSeluAlpha) * (exp(x) - T(1));
  }
  return x;
}

}  // namespace internal

// Per-batch buffers: pre-activations and activations of every layer, kept by
// ForwardBatch for BackwardBatch. Reuse one workspace across calls: it reallocates
// only when the batch size grows.
template <typename Scalar>
struct MlpWorkspace {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::vector<Matrix> pre;         // pre[l] = W_l h_{l-1} + b_l, n_l x N
  std::vector<Matrix> post;        // post[0] = input, post[l] = act(pre[l]); last = output
  Matrix delta;                    // scratch for the tangent and Jacobian passes
  Matrix delta_next;
  std::vector<Matrix> layer_delta; // dL/d pre[l] in the backward pass: one per layer, so
                                   // no buffer changes size from one batch to the next

  const Matrix& output() const { return post.back(); }
};

template <typename Scalar>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  Mlp() = default;
  // Zero parameters.
  explicit Mlp(MlpSpec spec);
  // Glorot-uniform weights (scaled for ReLU / SiLU), zero biases, drawn from rng.
  Mlp(MlpSpec spec, std::mt19937_64& rng);

  const MlpSpec& spec() const { return spec_; }
  int input_dim() const { return spec_.input_dim(); }
  int output_dim() const { return spec_.output_dim(); }
  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  const Vector& parameters() const { return parameters_; }
  Vector& mutable_parameters() { return parameters_; }
  // Throws std::invalid_argument if the size differs from num_parameters().
  void set_parameters(const Vector& parameters);

  // The same network in another scalar type (e.g. float for fast batched scoring).
  template <typename Other>
  Mlp<Other> Cast() const {
    Mlp<Other> out(spec_);
    out.set_parameters(parameters_.template cast<Other>());
    return out;
  }

  // One sample. T is Scalar, or ceres::Jet<Scalar, N> for derivatives w.r.t. input.
  template <typename T>
  void Forward(const T* input, T* output) const {
    ForwardImpl(spec_, parameters_.data(), input, output);
  }

  // One sample with parameters of type T (autodiff w.r.t. the parameters).
  template <typename T>
  static void ForwardWithParameters(const MlpSpec& spec, const T* parameters,
                                    const T* input, T* output) {
    ForwardImpl(spec, parameters, input, output);
  }

  // inputs: input_dim x N. Leaves every layer in `workspace`; workspace->output() is
  // output_dim x N.
  void ForwardBatch(const Eigen::Ref<const Matrix>& inputs,
                    MlpWorkspace<Scalar>* workspace) const;
  // The input of a batch of `columns` samples inside *workspace (input_dim x columns), to
  // be filled before ForwardInPlace: a gather straight into it saves copying the batch.
  Matrix& BatchInput(Eigen::Index columns, MlpWorkspace<Scalar>* workspace) const;
  // ForwardBatch on the batch already in BatchInput(..., workspace).
  void ForwardInPlace(MlpWorkspace<Scalar>* workspace) const;

  // Given dL/d output (output_dim x N) for the batch last passed to ForwardBatch with
  // this workspace, adds dL/d parameters to *gradient (size num_parameters()) and,
  // if input_gradient is not null, writes dL/d input (input_dim x N) into it.
  void BackwardBatch(const Eigen::Ref<const Matrix>& output_gradient,
                     MlpWorkspace<Scalar>* workspace, Vector* gradient,
                     Matrix* input_gradient = nullptr) const;

  // For the batch last passed to ForwardBatch with this workspace: d output / d input
  // times input_tangents (input_dim x N, one direction per sample) into
  // *output_tangents (output_dim x N). Uses the workspace's backward scratch.
  void TangentBatch(const Eigen::Ref<const Matrix>& input_tangents, MlpWorkspace<Scalar>* workspace,
                    Matrix* output_tangents) const;

  // For the batch last passed to ForwardBatch with this workspace: the Jacobian of the
  // output with respect to inputs first_input .. first_input + count - 1, as
  // output_dim x (count N), block c (columns c N .. c N + N - 1) holding d output / d input
  // (first_input + c) of every sample. One forward-mode pass of width count N.
  void JacobianBatch(int first_input, int count, MlpWorkspace<Scalar>* workspace, Matrix* jacobian) const;

 private:
  template <typename T, typename P>
  static void ForwardImpl(const MlpSpec& spec, const P* parameters, const T* input,
                          T* output);

  MlpSpec spec_;
  Vector parameters_;
};

template <typename Scalar>
template <typename T, typename P>
void Mlp<Scalar>::ForwardImpl(const MlpSpec& spec, const P* parameters, const T* input,
                              T* output) {
  // Two ping-pong buffers of the widest layer; plain loops so T may be a Jet and P a
  // plain number (Jet * double needs no conversion of the weights).
  int widest = 0;
  for (int w : spec.widths) widest = std::max(widest, w);
  std::vector<T> a(input, input + spec.input_dim()), b(widest);
  const P* p = parameters;
  for (int l = 0; l < spec.num_layers(); ++l) {
    const int n_in = spec.widths[l], n_out = spec.widths[l + 1];
    const P* weights = p;
    const P* bias = p + n_in * n_out;
    const bool last = l + 1 == spec.num_layers();
    for (int o = 0; o < n_out; ++o) {
      T sum = T(0) + bias[o];
      for (int i = 0; i < n_in; ++i) sum += weights[o + i * n_out] * a[i];
      b[o] = last ? sum : internal::Activate(spec.activation, sum);
    }
    p = bias + n_out;
    a.assign(b.begin(), b.begin() + n_out);
  }
  std::copy(a.begin(), a.end(), output);
}

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace hpn::models

#endif  // HPN_MODELS_MLP_H_
