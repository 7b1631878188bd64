#include "hpn/models/regression_objective.h"

#include <limits>
#include <numeric>

#include "hpn/rng.h"

namespace hpn::models {

RegressionObjective::RegressionObjective(RegressionNetwork* network,
                                         const Eigen::MatrixXd& inputs,
                                         const Eigen::MatrixXd& targets,
                                         const Eigen::MatrixXd& validation_inputs,
                                         const Eigen::MatrixXd& validation_targets,
                                         WrongActionHinge hinge, uint64_t seed)
    : network_(network),
      inputs_(inputs),
      targets_(targets),
      validation_inputs_(validation_inputs),
      validation_targets_(validation_targets),
      hinge_(hinge),
      rng_(DeriveSeed(seed, 0x68696e6765)) {}

double RegressionObjective::Evaluate(const std::vector<int64_t>& batch,
                                     std::vector<Eigen::VectorXd>* gradients) {
  const int64_t n = static_cast<int64_t>(batch.size());
  batch_inputs_.resize(inputs_.rows(), n);
  batch_targets_.resize(targets_.rows(), n);
  for (int64_t i = 0; i < n; ++i) {
    batch_inputs_.col(i) = inputs_.col(batch[i]);
    batch_targets_.col(i) = targets_.col(batch[i]);
  }
  const Eigen::ArrayXd inverse_scale2 =
      network_->output_normalizer().scale.array().square().inverse();
  const double per_sample = 1.0 / static_cast<double>(targets_.rows());

  gradient_ = network_->ForwardBatch(batch_inputs_, &ws_) - batch_targets_;  // residual
  const Eigen::ArrayXd errors =
      ((gradient_.array().square().colwise() * inverse_scale2).colwise().sum() * per_sample)
          .transpose();
  double loss = errors.mean();
  // d mean_i e_i / d y_hat = 2 r / s^2 / (d N)
  Eigen::ArrayXd weight = Eigen::ArrayXd::Constant(n, 1.0);

  if (hinge_.beta > 0.0 && n > 1) {
    // Wrong actions: a random permutation of the batch's actions.
    std::vector<int64_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    Shuffle(perm, rng_);
    shuffled_inputs_ = batch_inputs_;
    for (int64_t i = 0; i < n; ++i) {
      shuffled_inputs_.block(hinge_.action_offset, i, hinge_.action_dim, 1) =
          batch_inputs_.block(hinge_.action_offset, perm[i], hinge_.action_dim, 1);
    }
    shuffled_gradient_ = network_->ForwardBatch(shuffled_inputs_, &shuffled_ws_) - batch_targets_;
    const Eigen::ArrayXd shuffled_errors =
        ((shuffled_gradient_.array().square().colwise() * inverse_scale2).colwise().sum() *
         per_sample)
            .transpose();
    const Eigen::ArrayXd slack = hinge_.margin - (shuffled_errors - errors);
    const Eigen::ArrayXd active = (slack > 0.0).cast<double>();
    loss += hinge_.beta * (slack * active).mean();
    weight += hinge_.beta * active;
    shuffled_gradient_ = (shuffled_gradient_.array().colwise() * inverse_scale2).rowwise() *
                         (-hinge_.beta * active * 2.0 * per_sample / n).transpose();
    network_->BackwardBatch(shuffled_gradient_, &shuffled_ws_, &(*gradients)[0], nullptr);
  }
  gradient_ = (gradient_.array().colwise() * inverse_scale2).rowwise() *
              (weight * 2.0 * per_sample / n).transpose();
  network_->BackwardBatch(gradient_, &ws_, &(*gradients)[0], nullptr);
  return loss;
}

double RegressionObjective::ValidationLoss() {
  if (validation_inputs_.cols() == 0) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::ArrayXd inverse_scale2 =
      network_->output_normalizer().scale.array().square().inverse();
  RegressionNetwork::Workspace ws;
  const Eigen::MatrixXd r = network_->ForwardBatch(validation_inputs_, &ws) - validation_targets_;
  return (r.array().square().colwise() * inverse_scale2).sum() /
         static_cast<double>(r.size());
}

TrainSummary TrainRegression(RegressionNetwork* network, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                             const Eigen::MatrixXd& validation_inputs, const Eigen::MatrixXd& validation_targets,
                             int num_normalized, const WrongActionHinge& hinge, const TrainOptions& options) {
  network->FitNormalizers(inputs, targets, num_normalized);
  RegressionObjective objective(network, inputs, targets, validation_inputs, validation_targets, hinge, options.seed);
  return MinimizeWithAdam({{&network->mutable_mlp().mutable_parameters()}}, inputs.cols(), objective, options);
}

}  // namespace hpn::models
