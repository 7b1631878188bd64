// hpn/models/networks/regression_network.h: an MLP between normalisers, with an optional skip.
//
//   y = skip(x) + out.mean + out.scale * mlp((x - in.mean) / in.scale)
//
// where skip(x) copies the first skip_dim inputs onto the first skip_dim outputs (zero
// when skip_dim = 0). With x = [z; a], y = z' and skip_dim = dim z this is the residual
// dynamics z' = z + delta(z, a). The dynamics and habit models are this network with a
// noise model beside it; training sees its parameters as one block, mlp().parameters().
#ifndef HPN_MODELS_REGRESSION_NETWORK_H_
#define HPN_MODELS_REGRESSION_NETWORK_H_

#include <random>

#include <Eigen/Core>

#include "hpn/models/networks/mlp.h"
#include "hpn/models/networks/normalizer.h"

namespace hpn::models {

class RegressionNetwork {
 public:
  // Buffers of one training batch; reuse across batches.
  struct Workspace {
    MlpWorkspace<double> mlp;
    Eigen::MatrixXd normalized_inputs;
    Eigen::MatrixXd predictions;
    Eigen::MatrixXd scaled_gradient;
  };

  RegressionNetwork() = default;
  // spec.widths = {input, hidden..., output}; 0 <= skip_dim <= min(input, output).
  // Normalisers start as the identity; weights are drawn from rng.
  RegressionNetwork(const MlpSpec& spec, int skip_dim, std::mt19937_64& rng);

  int input_dim() const { return mlp_.input_dim(); }
  int output_dim() const { return mlp_.output_dim(); }
  int skip_dim() const { return skip_dim_; }
  const Mlp<double>& mlp() const { return mlp_; }
  Mlp<double>& mutable_mlp() { return mlp_; }
  const Normalizer& input_normalizer() const { return input_; }
  const Normalizer& output_normalizer() const { return output_; }
  void set_normalizers(Normalizer input, Normalizer output);

  // Standardises the first num_normalized inputs (the rest, e.g. one-hot codes, pass
  // through) and the targets net of the skip, from training data (one sample per column).
  void FitNormalizers(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                      int num_normalized);
  // targets - skip(inputs): what the MLP between the normalisers predicts.
  Eigen::MatrixXd NetOfSkip(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) const;

  // One sample; T may be ceres::Jet (derivatives w.r.t. the input).
  template <typename T>
  void Predict(const T* x, T* y) const;

  Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& inputs) const;

  // Training: predictions for a batch, then gradients given dL/dy.
  const Eigen::MatrixXd& ForwardBatch(const Eigen::MatrixXd& inputs, Workspace* ws) const;
  // Adds dL/d parameters to *gradient; writes dL/dx into *input_gradient if not null.
  void BackwardBatch(const Eigen::MatrixXd& output_gradient, Workspace* ws,
                     Eigen::VectorXd* gradient, Eigen::MatrixXd* input_gradient) const;

 private:
  Mlp<double> mlp_;
  int skip_dim_ = 0;
  Normalizer input_;
  Normalizer output_;
};

template <typename T>
void RegressionNetwork::Predict(const T* x, T* y) const {
  const int n_in = input_dim(), n_out = output_dim();
  std::vector<T> normalized(n_in), out(n_out);
  for (int i = 0; i < n_in; ++i) normalized[i] = (x[i] - input_.mean[i]) / input_.scale[i];
  mlp_.Forward(normalized.data(), out.data());
  for (int o = 0; o < n_out; ++o) {
    y[o] = out[o] * output_.scale[o] + output_.mean[o];
    if (o < skip_dim_) y[o] += x[o];
  }
}

}  // namespace hpn::models

#endif  // HPN_MODELS_REGRESSION_NETWORK_H_
