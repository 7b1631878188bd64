// hpn/models/networks/folded_network.h: a RegressionNetwork with its normalisers folded into the
// first and last layers, in any scalar type, for fast batched evaluation.
//
//   W_1' = W_1 diag(1 / s_in),         b_1' = b_1 - W_1 (m_in / s_in)
//   W_L' = diag(s_out) W_L,            b_L' = s_out * b_L + m_out
//   y    = skip(x) + mlp'(x)
//
// The same function as the RegressionNetwork (up to rounding), with two passes over
// memory fewer per batch; Fold<float> gives the float32 scoring path.
#ifndef HPN_MODELS_FOLDED_NETWORK_H_
#define HPN_MODELS_FOLDED_NETWORK_H_

#include <Eigen/Core>

#include "hpn/models/networks/mlp.h"
#include "hpn/models/networks/regression_network.h"

namespace hpn::models {

template <typename Scalar>
struct FoldedNetwork {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  Mlp<Scalar> mlp;
  int skip_dim = 0;

  // inputs: input_dim x N; leaves the output (output_dim x N) in ws->output(), skip added.
  void ForwardBatch(const Eigen::Ref<const Matrix>& inputs, MlpWorkspace<Scalar>* ws) const {
    mlp.ForwardBatch(inputs, ws);
    ws->post.back().topRows(skip_dim) += inputs.topRows(skip_dim);
  }
};

template <typename Scalar>
FoldedNetwork<Scalar> Fold(const RegressionNetwork& network) {
  const MlpSpec& spec = network.mlp().spec();
  Eigen::VectorXd p = network.mlp().parameters();
  const Normalizer& in = network.input_normalizer();
  const Normalizer& out = network.output_normalizer();
  {  // first layer: absorb the input standardisation
    const int n_in = spec.widths[0], n_out = spec.widths[1];
    Eigen::Map<Eigen::MatrixXd> w(p.data(), n_out, n_in);
    Eigen::Map<Eigen::VectorXd> b(p.data() + n_in * n_out, n_out);
    b -= w * in.mean.cwiseQuotient(in.scale);
    w = w * in.scale.cwiseInverse().asDiagonal();
  }
  {  // last layer: absorb the output de-standardisation
    const int l = spec.num_layers() - 1;
    const int n_in = spec.widths[l], n_out = spec.widths[l + 1];
    Eigen::Map<Eigen::MatrixXd> w(p.data() + spec.weight_offset(l), n_out, n_in);
    Eigen::Map<Eigen::VectorXd> b(p.data() + spec.weight_offset(l) + n_in * n_out, n_out);
    w = out.scale.asDiagonal() * w;
    b = out.scale.cwiseProduct(b) + out.mean;
  }
  FoldedNetwork<Scalar> folded{Mlp<Scalar>(spec), network.skip_dim()};
  folded.mlp.set_parameters(p.cast<Scalar>());
  return folded;
}

}  // namespace hpn::models

#endif  // HPN_MODELS_FOLDED_NETWORK_H_
