#include "hpn/models/networks/mlp.h"

#include <cmath>
#include <string>
#include <type_traits>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

int MlpSpec::num_parameters() const {
  int total = 0;
  for (int l = 0; l < num_layers(); ++l) total += (widths[l] + 1) * widths[l + 1];
  return total;
}

int MlpSpec::weight_offset(int layer) const {
  int offset = 0;
  for (int l = 0; l < layer; ++l) offset += (widths[l] + 1) * widths[l + 1];
  return offset;
}

void MlpSpec::Validate() const {
  if (widths.size() < 2) {
    hpn::internal::ThrowInvalidArgument("MlpSpec::Validate",
                                        "widths has " + std::to_string(widths.size()) +
                                            " entries, but needs input and output.");
  }
  for (size_t i = 0; i < widths.size(); ++i) {
    if (widths[i] < 1) {
      hpn::internal::ThrowInvalidArgument(
          "MlpSpec::Validate", "widths[" + std::to_string(i) + "] is " +
                                   std::to_string(widths[i]) + ", but must be positive.");
    }
  }
}

template <typename Scalar>
Mlp<Scalar>::Mlp(MlpSpec spec) : spec_(std::move(spec)) {
  spec_.Validate();
  parameters_ = Vector::Zero(spec_.num_parameters());
}

template <typename Scalar>
Mlp<Scalar>::Mlp(MlpSpec spec, std::mt19937_64& rng) : Mlp(std::move(spec)) {
  // Glorot uniform keeps activations O(1) through tanh; ReLU-like units get the
  // sqrt(2) gain of He et al.
  const double gain = spec_.activation == Activation::kTanh ? 1.0 : std::sqrt(2.0);
  for (int l = 0; l < spec_.num_layers(); ++l) {
    const int n_in = spec_.widths[l], n_out = spec_.widths[l + 1];
    const double limit = gain * std::sqrt(6.0 / (n_in + n_out));
    Scalar* w = parameters_.data() + spec_.weight_offset(l);
    for (int i = 0; i < n_in * n_out; ++i) {
      w[i] = static_cast<Scalar>(Uniform(rng, -limit, limit));
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::set_parameters(const Vector& parameters) {
  hpn::internal::CheckSizeMatch("Mlp::set_parameters", "parameters", parameters.size(),
                                "num_parameters()", num_parameters());
  parameters_ = parameters;
}

namespace {

// tanh through exp: Eigen vectorises exp for double but not tanh (its double tanh runs
// at a few percent of the GEMM rate). 1 - 2 / (e^{2x} + 1) has an absolute error of a
// few ulp of 1; |x| is capped at 20, where tanh is 1 to double precision.
template <typename Matrix>
void FastTanh(const Matrix& pre, Matrix* post) {
  using Scalar = typename Matrix::Scalar;
  if constexpr (std::is_same_v<Scalar, double>) {
    *post = Scalar(1) -
            Scalar(2) / ((Scalar(2) * pre.array().min(Scalar(20)).max(Scalar(-20))).exp() + Scalar(1));
  } else {
    *post = pre.array().tanh();
  }
}

template <typename Matrix>
void ApplyActivation(Activation activation, const Matrix& pre, Matrix* post) {
  using Scalar = typename Matrix::Scalar;
  switch (activation) {
    case Activation::kTanh: FastTanh(pre, post); break;
    case Activation::kRelu: *post = pre.cwiseMax(Scalar(0)); break;
    case Activation::kSilu:
      *post = (pre.array() / (Scalar(1) + (-pre.array()).exp())).matrix();
      break;
    case Activation::kSelu: {
      const Scalar scale(internal::kSeluScale), scaled_alpha(internal::kSeluScale * internal::kSeluAlpha);
      // Branch-free (Eigen's select is not vectorised): exp(min(x, 0)) - 1 is 0 for x > 0.
      *post = (scale * pre.array().max(Scalar(0)) + scaled_alpha * (pre.array().min(Scalar(0)).exp() - Scalar(1)))
                  .matrix();
      break;
    }
  }
}

// delta *= act'(pre), with post = act(pre) where that is cheaper; delta may be a block.
template <typename Matrix, typename Target>
void MultiplyByDerivative(Activation activation, const Matrix& pre, const Matrix& post,
                          Target&& delta) {
  using Scalar = typename Matrix::Scalar;
  switch (activation) {
    case Activation::kTanh:
      delta.array() *= Scalar(1) - post.array().square();
      break;
    case Activation::kRelu:
      delta.array() *= (pre.array() > Scalar(0)).template cast<Scalar>();
      break;
    case Activation::kSilu: {
      const auto s = (Scalar(1) / (Scalar(1) + (-pre.array()).exp())).eval();
      delta.array() *= s * (Scalar(1) + pre.array() * (Scalar(1) - s));
      break;
    }
    case Activation::kSelu: {
      // selu'(x) = scale for x > 0, selu(x) + scale * alpha below.
      const Scalar scale(internal::kSeluScale), scaled_alpha(internal::kSeluScale * internal::kSeluAlpha);
      const auto positive = (pre.array() > Scalar(0)).template cast<Scalar>();
      delta.array() *= positive * scale + (Scalar(1) - positive) * (post.array() + scaled_alpha);
      break;
    }
  }
}

}  // namespace

template <typename Scalar>
void Mlp<Scalar>::ForwardBatch(const Eigen::Ref<const Matrix>& inputs,
                               MlpWorkspace<Scalar>* ws) const {
  hpn::internal::CheckSizeMatch("Mlp::ForwardBatch", "inputs.rows()", inputs.rows(),
                                "input_dim()", input_dim());
  BatchInput(inputs.cols(), ws) = inputs;
  ForwardInPlace(ws);
}

template <typename Scalar>
typename Mlp<Scalar>::Matrix& Mlp<Scalar>::BatchInput(Eigen::Index columns, MlpWorkspace<Scalar>* ws) const {
  ws->pre.resize(spec_.num_layers());
  ws->post.resize(spec_.num_layers() + 1);
  ws->post[0].resize(input_dim(), columns);
  return ws->post[0];
}

template <typename Scalar>
void Mlp<Scalar>::ForwardInPlace(MlpWorkspace<Scalar>* ws) const {
  if (ws->post.empty() || ws->post[0].rows() != input_dim()) {
    hpn::internal::ThrowInvalidArgument("Mlp::ForwardInPlace", "fill BatchInput(N, workspace) first.");
  }
  const int layers = spec_.num_layers();
  if (static_cast<int>(ws->pre.size()) != layers || static_cast<int>(ws->post.size()) != layers + 1) {
    hpn::internal::ThrowInvalidArgument("Mlp::ForwardInPlace", "the workspace was prepared for another network.");
  }
  for (int l = 0; l < layers; ++l) {
    const int n_in = spec_.widths[l], n_out = spec_.widths[l + 1];
    const Scalar* p = parameters_.data() + spec_.weight_offset(l);
    const Eigen::Map<const Matrix> w(p, n_out, n_in);
    const Eigen::Map<const Vector> b(p + n_in * n_out, n_out);
    Matrix& pre = ws->pre[l];
    pre.noalias() = w * ws->post[l];
    pre.colwise() += b;
    if (l + 1 == layers) {
      ws->post[l + 1] = pre;
    } else {
      ApplyActivation(spec_.activation, pre, &ws->post[l + 1]);
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::BackwardBatch(const Eigen::Ref<const Matrix>& output_gradient,
                                MlpWorkspace<Scalar>* ws, Vector* gradient,
                                Matrix* input_gradient) const {
  const int layers = spec_.num_layers();
  if (static_cast<int>(ws->pre.size()) != layers ||
      output_gradient.cols() != ws->post[0].cols() ||
      output_gradient.rows() != output_dim()) {
    hpn::internal::ThrowInvalidArgument(
        "Mlp::BackwardBatch",
        "output_gradient must be output_dim x N for the batch of the last ForwardBatch.");
  }
  hpn::internal::CheckSizeMatch("Mlp::BackwardBatch", "gradient", gradient->size(),
                                "num_parameters()", num_parameters());
  ws->layer_delta.resize(layers);
  ws->layer_delta[layers - 1] = output_gradient;
  for (int l = layers - 1; l >= 0; --l) {
    const int n_in = spec_.widths[l], n_out = spec_.widths[l + 1];
    const int offset = spec_.weight_offset(l);
    Matrix& delta = ws->layer_delta[l];
    if (l + 1 < layers) {
      MultiplyByDerivative(spec_.activation, ws->pre[l], ws->post[l + 1], delta);
    }
    Eigen::Map<Matrix> grad_w(gradient->data() + offset, n_out, n_in);
    Eigen::Map<Vector> grad_b(gradient->data() + offset + n_in * n_out, n_out);
    grad_w.noalias() += delta * ws->post[l].transpose();
    grad_b += delta.rowwise().sum();
    const Eigen::Map<const Matrix> w(parameters_.data() + offset, n_out, n_in);
    if (l > 0) {
      ws->layer_delta[l - 1].noalias() = w.transpose() * delta;
    } else if (input_gradient != nullptr) {
      input_gradient->noalias() = w.transpose() * delta;
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::TangentBatch(const Eigen::Ref<const Matrix>& input_tangents, MlpWorkspace<Scalar>* ws,
                               Matrix* output_tangents) const {
  const int layers = spec_.num_layers();
  if (static_cast<int>(ws->pre.size()) != layers || input_tangents.cols() != ws->post[0].cols() ||
      input_tangents.rows() != input_dim()) {
    hpn::internal::ThrowInvalidArgument(
        "Mlp::TangentBatch", "input_tangents must be input_dim x N for the batch of the last ForwardBatch.");
  }
  ws->delta = input_tangents;
  for (int l = 0; l < layers; ++l) {
    const int n_in = spec_.widths[l], n_out = spec_.widths[l + 1];
    const Eigen::Map<const Matrix> w(parameters_.data() + spec_.weight_offset(l), n_out, n_in);
    ws->delta_next.noalias() = w * ws->delta;
    if (l + 1 < layers) MultiplyByDerivative(spec_.activation, ws->pre[l], ws->post[l + 1], ws->delta_next);
    std::swap(ws->delta, ws->delta_next);
  }
  *output_tangents = ws->delta;
}

template <typename Scalar>
void Mlp<Scalar>::JacobianBatch(int first_input, int count, MlpWorkspace<Scalar>* ws, Matrix* jacobian) const {
  const int layers = spec_.num_layers();
  if (static_cast<int>(ws->pre.size()) != layers) {
    hpn::internal::ThrowInvalidArgument("Mlp::JacobianBatch", "call ForwardBatch with this workspace first.");
  }
  hpn::internal::CheckInRange("Mlp::JacobianBatch", "first_input", first_input, 0, input_dim() - 1);
  hpn::internal::CheckInRange("Mlp::JacobianBatch", "count", count, 1, input_dim() - first_input);
  const Eigen::Index n = ws->post[0].cols();
  // Layer 1 maps the unit tangent e_j to column j of W_1, the same for every sample.
  const Eigen::Map<const Matrix> w1(parameters_.data(), spec_.widths[1], spec_.widths[0]);
  ws->delta.resize(spec_.widths[1], count * n);
  for (int c = 0; c < count; ++c) ws->delta.middleCols(c * n, n) = w1.col(first_input + c).replicate(1, n);
  for (int l = 0; l < layers; ++l) {
    if (l > 0) {
      const int n_in = spec_.widths[l], n_out = spec_.widths[l + 1];
      const Eigen::Map<const Matrix> w(parameters_.data() + spec_.weight_offset(l), n_out, n_in);
      ws->delta_next.noalias() = w * ws->delta;
      std::swap(ws->delta, ws->delta_next);
    }
    if (l + 1 < layers) {
      for (int c = 0; c < count; ++c) {
        MultiplyByDerivative(spec_.activation, ws->pre[l], ws->post[l + 1], ws->delta.middleCols(c * n, n));
      }
    }
  }
  *jacobian = ws->delta;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace hpn::models
