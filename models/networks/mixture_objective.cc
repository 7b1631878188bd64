#include "hpn/models/networks/mixture_objective.h"

#include <limits>

#include "hpn/internal/check.h"
#include "hpn/models/networks/normalizer.h"

namespace hpn::models {

MixtureObjective::MixtureObjective(RegressionNetwork* network, const densities::MixtureHead& head, const Eigen::MatrixXd& inputs,
                                   const Eigen::MatrixXd& actions, const Eigen::MatrixXd& validation_inputs,
                                   const Eigen::MatrixXd& validation_actions)
    : network_(network),
      head_(head),
      inputs_(inputs),
      actions_(actions),
      validation_inputs_(validation_inputs),
      validation_actions_(validation_actions) {}

double MixtureObjective::Evaluate(const std::vector<int64_t>& batch, std::vector<Eigen::VectorXd>* gradients) {
  const int64_t n = static_cast<int64_t>(batch.size());
  batch_inputs_.resize(inputs_.rows(), n);
  batch_actions_.resize(actions_.rows(), n);
  for (int64_t i = 0; i < n; ++i) {
    batch_inputs_.col(i) = inputs_.col(batch[i]);
    batch_actions_.col(i) = actions_.col(batch[i]);
  }
  const Eigen::MatrixXd& y = network_->ForwardBatch(batch_inputs_, &ws_);
  const double loss = head_.NegativeLogDensityAndGradient(y, batch_actions_, &gradient_).mean();
  gradient_ /= static_cast<double>(n);  // of the batch's mean
  network_->BackwardBatch(gradient_, &ws_, &(*gradients)[0], nullptr);
  return loss;
}

double MixtureObjective::ValidationLoss() {
  if (validation_inputs_.cols() == 0) return std::numeric_limits<double>::quiet_NaN();
  RegressionNetwork::Workspace ws;
  return -head_.LogDensityBlock(network_->ForwardBatch(validation_inputs_, &ws), validation_actions_).mean();
}

TrainSummary TrainMixture(RegressionNetwork* network, densities::MixtureHead* head, double min_sigma, const Eigen::MatrixXd& inputs,
                          const Eigen::MatrixXd& actions, const Eigen::MatrixXd& validation_inputs,
                          const Eigen::MatrixXd& validation_actions, int num_normalized, const TrainOptions& options) {
  constexpr const char* kFunction = "TrainMixture";
  hpn::internal::CheckPositive(kFunction, "min_sigma", min_sigma);
  hpn::internal::CheckSizeMatch(kFunction, "the network's output_dim()", network->output_dim(), "the head's raw_dim()",
                                head->raw_dim());
  hpn::internal::CheckSizeMatch(kFunction, "actions.cols()", actions.cols(), "inputs.cols()", inputs.cols());
  const int num = head->components(), d = head->dim();
  Normalizer input = Normalizer::FitLeading(inputs, num_normalized);
  const Normalizer spread = Normalizer::Fit(actions);
  Normalizer output = Normalizer::Identity(head->raw_dim());
  *head = densities::MixtureHead(num, min_sigma * spread.scale);
  for (int c = 0; c < num; ++c) {
    for (int i = 0; i < d; ++i) {
      output.mean[head->mean_row(c, i)] = spread.mean[i];  // means: standardised like the actions
      output.scale[head->mean_row(c, i)] = spread.scale[i];
      output.mean[head->scale_row(c, i)] = std::log(spread.scale[i]);  // log-scales: shifted by log std(a)
    }
  }
  network->set_normalizers(std::move(input), std::move(output));
  MixtureObjective objective(network, *head, inputs, actions, validation_inputs, validation_actions);
  return MinimizeWithAdam({{&network->mutable_mlp().mutable_parameters()}}, inputs.cols(), objective, options);
}

}  // namespace hpn::models
