#include "hpn/models/networks/regression_objective.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include <tbb/parallel_for.h>

#include "hpn/rng.h"

namespace hpn::models {

template <typename Scalar>
StandardizedSamples<Scalar> StandardizedSamples<Scalar>::From(const RegressionNetwork& network,
                                                              const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  StandardizedSamples<Scalar> s;
  if (x.cols() == 0) return s;
  const Normalizer &in = network.input_normalizer(), &out = network.output_normalizer();
  s.inputs = in.Normalize(x).template cast<Scalar>();
  s.targets = out.Normalize(network.NetOfSkip(x, y)).template cast<Scalar>();
  return s;
}

// One block's buffers, allocated by its first batch and reused by every later one.
template <typename Scalar>
struct BasicRegressionObjective<Scalar>::Block {
  MlpWorkspace<Scalar> ws, shuffled_ws;
  Matrix targets, residual, shuffled_residual;
  Vector gradient;
  double loss = 0.0;  // the block's samples' losses, summed
};

template <typename Scalar>
BasicRegressionObjective<Scalar>::BasicRegressionObjective(Mlp<Scalar>* mlp, StandardizedSamples<Scalar> train,
                                                           StandardizedSamples<Scalar> validation,
                                                           WrongActionHinge hinge, uint64_t seed, int block_columns)
    : mlp_(mlp),
      train_(std::move(train)),
      validation_(std::move(validation)),
      hinge_(hinge),
      rng_(DeriveSeed(seed, 0x68696e6765)),
      block_columns_(block_columns) {
  hpn::internal::CheckPositive("RegressionObjective", "block_columns", block_columns);
}

template <typename Scalar>
BasicRegressionObjective<Scalar>::~BasicRegressionObjective() = default;

template <typename Scalar>
typename BasicRegressionObjective<Scalar>::Block& BasicRegressionObjective<Scalar>::BlockFor(int64_t columns,
                                                                                             int64_t index) {
  std::unique_ptr<Block>& slot = columns == block_columns_ ? full_blocks_[index] : tail_block_;
  if (!slot) slot = std::make_unique<Block>();
  return *slot;
}

template <typename Scalar>
double BasicRegressionObjective<Scalar>::Evaluate(const std::vector<int64_t>& batch, std::vector<Vector>* gradients) {
  return EvaluateShare(batch, 0, static_cast<int64_t>(batch.size()), gradients);
}

// The blocks start at the share's first column: where the shares fall on block
// boundaries (batch 256 on 2 ranks) each rank sums what one process sums for its blocks.
// The hinge's permutation is drawn over the whole batch on every rank (the same stream,
// an empty share too), so each share pairs the wrong actions one process does.
template <typename Scalar>
double BasicRegressionObjective<Scalar>::EvaluateShare(const std::vector<int64_t>& batch, int64_t share_first,
                                                       int64_t share_count, std::vector<Vector>* gradients) {
  const int64_t n = static_cast<int64_t>(batch.size());
  const int64_t num_blocks = (share_count + block_columns_ - 1) / block_columns_;
  if (static_cast<int64_t>(full_blocks_.size()) < num_blocks) full_blocks_.resize(num_blocks);
  const bool hinged = hinge_.beta > 0.0 && n > 1;
  if (hinged) {  // wrong actions: a permutation of the batch's actions, drawn before the blocks split
    permutation_.resize(n);
    std::iota(permutation_.begin(), permutation_.end(), int64_t{0});
    Shuffle(permutation_, rng_);
  }
  // Block pointers are fixed before the parallel loop: no block is created inside it.
  std::vector<Block*>& blocks = batch_blocks_;
  blocks.resize(num_blocks);
  for (int64_t b = 0; b < num_blocks; ++b) {
    blocks[b] = &BlockFor(std::min<int64_t>(block_columns_, share_count - b * block_columns_), b);
  }
  const Scalar per_sample = Scalar(1) / static_cast<Scalar>(train_.targets.rows());
  const Scalar scale = Scalar(2) * per_sample / static_cast<Scalar>(n);  // d mean_i e_i / d output
  const Scalar beta = static_cast<Scalar>(hinge_.beta), margin = static_cast<Scalar>(hinge_.margin);
  tbb::parallel_for(int64_t{0}, num_blocks, [&](int64_t b) {
    const int64_t first = share_first + b * block_columns_;
    const int64_t cols = std::min<int64_t>(block_columns_, share_first + share_count - first);
    Block& block = *blocks[b];
    Matrix& x = mlp_->BatchInput(cols, &block.ws);
    block.targets.resize(train_.targets.rows(), cols);
    for (int64_t i = 0; i < cols; ++i) {
      x.col(i) = train_.inputs.col(batch[first + i]);
      block.targets.col(i) = train_.targets.col(batch[first + i]);
    }
    mlp_->ForwardInPlace(&block.ws);
    block.residual = block.ws.output() - block.targets;
    block.gradient.setZero(mlp_->num_parameters());
    double loss = 0.0;
    if (hinged) {
      Matrix& shuffled = mlp_->BatchInput(cols, &block.shuffled_ws);
      shuffled = x;
      for (int64_t i = 0; i < cols; ++i) {
        shuffled.col(i).segment(hinge_.action_offset, hinge_.action_dim) =
            train_.inputs.col(batch[permutation_[first + i]]).segment(hinge_.action_offset, hinge_.action_dim);
      }
      mlp_->ForwardInPlace(&block.shuffled_ws);
      block.shuffled_residual = block.shuffled_ws.output() - block.targets;
      for (int64_t i = 0; i < cols; ++i) {
        const Scalar error = block.residual.col(i).squaredNorm() * per_sample;
        const Scalar shuffled_error = block.shuffled_residual.col(i).squaredNorm() * per_sample;
        const Scalar slack = margin - (shuffled_error - error);
        const Scalar active = slack > Scalar(0) ? Scalar(1) : Scalar(0);
        loss += static_cast<double>(error + beta * active * slack);
        block.residual.col(i) *= (Scalar(1) + beta * active) * scale;
        block.shuffled_residual.col(i) *= -beta * active * scale;
      }
      mlp_->BackwardBatch(block.shuffled_residual, &block.shuffled_ws, &block.gradient, nullptr);
    } else {
      loss = static_cast<double>(block.residual.squaredNorm() * per_sample);
      block.residual *= scale;
    }
    mlp_->BackwardBatch(block.residual, &block.ws, &block.gradient, nullptr);
    block.loss = loss;
  });
  // The blocks' sum in block order, whatever the threads did; segments of the parameters
  // in parallel.
  Vector& gradient = (*gradients)[0];
  constexpr Eigen::Index kSegment = 4096;
  tbb::parallel_for(Eigen::Index{0}, (gradient.size() + kSegment - 1) / kSegment, [&](Eigen::Index s) {
    const Eigen::Index first = s * kSegment, size = std::min(kSegment, gradient.size() - first);
    for (const Block* block : blocks) gradient.segment(first, size) += block->gradient.segment(first, size);
  });
  double loss = 0.0;
  for (const Block* block : blocks) loss += block->loss;
  return loss / static_cast<double>(n);
}

template <typename Scalar>
double BasicRegressionObjective<Scalar>::ValidationLoss() {
  const int64_t n = validation_.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const int64_t num_blocks = (n + block_columns_ - 1) / block_columns_;
  std::vector<double> sums(num_blocks);
  validation_workspaces_.resize(num_blocks);
  tbb::parallel_for(int64_t{0}, num_blocks, [&](int64_t b) {
    const int64_t first = b * block_columns_, cols = std::min<int64_t>(block_columns_, n - first);
    MlpWorkspace<Scalar>& ws = validation_workspaces_[b];
    mlp_->ForwardBatch(validation_.inputs.middleCols(first, cols), &ws);
    sums[b] = static_cast<double>((ws.output() - validation_.targets.middleCols(first, cols)).squaredNorm());
  });
  return std::accumulate(sums.begin(), sums.end(), 0.0) / static_cast<double>(n * validation_.targets.rows());
}

template struct StandardizedSamples<float>;
template struct StandardizedSamples<double>;
template class BasicRegressionObjective<float>;
template class BasicRegressionObjective<double>;

namespace {

template <typename Scalar>
TrainSummary TrainStandardized(Mlp<Scalar>* mlp, const RegressionNetwork& network, const Eigen::MatrixXd& inputs,
                               const Eigen::MatrixXd& targets, const Eigen::MatrixXd& validation_inputs,
                               const Eigen::MatrixXd& validation_targets, const WrongActionHinge& hinge,
                               const TrainOptions& options) {
  BasicRegressionObjective<Scalar> objective(
      mlp, StandardizedSamples<Scalar>::From(network, inputs, targets),
      StandardizedSamples<Scalar>::From(network, validation_inputs, validation_targets), hinge, options.seed,
      options.block_columns);
  return MinimizeWithAdam<Scalar>({{&mlp->mutable_parameters()}}, inputs.cols(), objective, options);
}

}  // namespace

TrainSummary TrainRegression(RegressionNetwork* network, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                             const Eigen::MatrixXd& validation_inputs, const Eigen::MatrixXd& validation_targets,
                             int num_normalized, const WrongActionHinge& hinge, const TrainOptions& options) {
  options.Validate();
  // Wrong actions permute standardised action rows against fixed targets, which are net
  // of the skipped rows: the actions must lie past them.
  if (hinge.beta > 0.0 && hinge.action_offset < network->skip_dim()) {
    hpn::internal::ThrowInvalidArgument("TrainRegression", "hinge", "action rows overlap the skipped rows.");
  }
  network->FitNormalizers(inputs, targets, num_normalized);
  if (options.precision == Precision::kFloat64) {
    return TrainStandardized(&network->mutable_mlp(), *network, inputs, targets, validation_inputs,
                             validation_targets, hinge, options);
  }
  Mlp<float> mlp = network->mlp().Cast<float>();
  const TrainSummary summary =
      TrainStandardized(&mlp, *network, inputs, targets, validation_inputs, validation_targets, hinge, options);
  network->mutable_mlp().set_parameters(mlp.parameters().cast<double>());
  return summary;
}

}  // namespace hpn::models
