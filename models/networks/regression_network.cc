#include "hpn/models/networks/regression_network.h"

#include <algorithm>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "hpn/internal/check.h"

namespace hpn::models {

RegressionNetwork::RegressionNetwork(const MlpSpec& spec, int skip_dim, std::mt19937_64& rng)
    : mlp_(spec, rng), skip_dim_(skip_dim) {
  hpn::internal::CheckInRange("RegressionNetwork", "skip_dim", skip_dim, 0,
                              std::min(spec.input_dim(), spec.output_dim()));
  input_ = Normalizer::Identity(spec.input_dim());
  output_ = Normalizer::Identity(spec.output_dim());
}

void RegressionNetwork::set_normalizers(Normalizer input, Normalizer output) {
  hpn::internal::CheckSizeMatch("RegressionNetwork::set_normalizers", "input.dim()",
                                input.dim(), "input_dim()", input_dim());
  hpn::internal::CheckSizeMatch("RegressionNetwork::set_normalizers", "output.dim()",
                                output.dim(), "output_dim()", output_dim());
  input_ = std::move(input);
  output_ = std::move(output);
}

void RegressionNetwork::FitNormalizers(const Eigen::MatrixXd& inputs,
                                       const Eigen::MatrixXd& targets, int num_normalized) {
  hpn::internal::CheckSizeMatch("RegressionNetwork::FitNormalizers", "inputs.rows()",
                                inputs.rows(), "input_dim()", input_dim());
  hpn::internal::CheckSizeMatch("RegressionNetwork::FitNormalizers", "targets.cols()",
                                targets.cols(), "inputs.cols()", inputs.cols());
  Normalizer input = Normalizer::FitLeading(inputs, num_normalized);
  set_normalizers(std::move(input), Normalizer::Fit(NetOfSkip(inputs, targets)));
}

Eigen::MatrixXd RegressionNetwork::NetOfSkip(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) const {
  Eigen::MatrixXd net = targets;
  net.topRows(skip_dim_) -= inputs.topRows(skip_dim_);
  return net;
}

Eigen::MatrixXd RegressionNetwork::PredictBatch(const Eigen::MatrixXd& inputs) const {
  hpn::internal::CheckSizeMatch("RegressionNetwork::PredictBatch", "inputs.rows()", inputs.rows(), "input_dim()",
                                input_dim());
  // Blocks of columns, each thread with one workspace of a block's width: a whole-batch
  // workspace would touch (and fault in) megabytes of fresh memory on every call.
  constexpr Eigen::Index kColumns = 256;
  const Eigen::Index n = inputs.cols();
  Eigen::MatrixXd out(output_dim(), n);
  tbb::enumerable_thread_specific<Workspace> workspaces;
  tbb::parallel_for(Eigen::Index{0}, (n + kColumns - 1) / kColumns, [&](Eigen::Index b) {
    const Eigen::Index first = b * kColumns, cols = std::min(kColumns, n - first);
    out.middleCols(first, cols) = ForwardBatch(inputs.middleCols(first, cols), &workspaces.local());
  });
  return out;
}

const Eigen::MatrixXd& RegressionNetwork::ForwardBatch(const Eigen::MatrixXd& inputs,
                                                       Workspace* ws) const {
  hpn::internal::CheckSizeMatch("RegressionNetwork::ForwardBatch", "inputs.rows()",
                                inputs.rows(), "input_dim()", input_dim());
  ws->normalized_inputs = input_.Normalize(inputs);
  mlp_.ForwardBatch(ws->normalized_inputs, &ws->mlp);
  ws->predictions = output_.Denormalize(ws->mlp.output());
  ws->predictions.topRows(skip_dim_) += inputs.topRows(skip_dim_);
  return ws->predictions;
}

void RegressionNetwork::BackwardBatch(const Eigen::MatrixXd& output_gradient, Workspace* ws,
                                      Eigen::VectorXd* gradient,
                                      Eigen::MatrixXd* input_gradient) const {
  // y = skip + mean + scale * m(x_n): dL/dm = scale * dL/dy; dL/dx = dL/dx_n / scale
  // (+ dL/dy on the skipped rows).
  ws->scaled_gradient = output_gradient.array().colwise() * output_.scale.array();
  mlp_.BackwardBatch(ws->scaled_gradient, &ws->mlp, gradient, input_gradient);
  if (input_gradient != nullptr) {
    input_gradient->array().colwise() /= input_.scale.array();
    input_gradient->topRows(skip_dim_) += output_gradient.topRows(skip_dim_);
  }
}

}  // namespace hpn::models
