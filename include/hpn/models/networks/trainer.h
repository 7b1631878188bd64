// hpn/models/networks/trainer.h: the Adam optimiser every hpn trainer steps (BasicAdam: a
// state per parameter block and the cosine learning-rate schedule), and the minibatch loop
// over it (MinimizeWithAdam: a validation split and early stopping).
//
// A model's parameters are blocks (one per network). A block marked constant is held
// fixed -- the same idea as Ceres' SetParameterBlockConstant -- which is how the
// adaptation regimes freeze f* without a second training loop (docs/method.md §4).
//
// The loop is deterministic for a seed: the minibatch order comes from
// std::mt19937_64(seed), and nothing else draws. It runs in float32 or float64
// (TrainOptions::precision; the objective decides which it supports). An objective may
// cut each minibatch into column blocks of `block_columns` and evaluate them in parallel:
// it sums the blocks' gradients in block order, so the thread count never changes a bit.
//
//   hpn::models::TrainOptions options;
//   options.seed = 3;
//   TrainSummary s = hpn::models::MinimizeWithAdam({{&params}}, num_samples, objective,
//                                                  options);
#ifndef HPN_MODELS_TRAINER_H_
#define HPN_MODELS_TRAINER_H_

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/job_ranks.h"
#include "hpn/precision.h"

namespace hpn::models {

template <typename Scalar>
struct BasicParameterBlock {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* values = nullptr;
  bool constant = false;
};
using ParameterBlock = BasicParameterBlock<double>;

struct TrainProgress {
  int epoch = 0;           // 1-based, just finished
  int num_epochs = 0;
  double train_loss = 0.0;
  double validation_loss = 0.0;  // NaN without a validation set
  double seconds = 0.0;          // since training began
  int network = 0;               // which of several networks trained at once (a habit set's operator)
};

struct TrainOptions {
  int epochs = 60;
  int batch_size = 256;
  double learning_rate = 1e-3;
  double final_learning_rate_fraction = 0.05;  // cosine decay to lr * this
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double weight_decay = 0.0;       // decoupled (AdamW)
  double validation_fraction = 0.1;
  int patience = 10;               // epochs without a better validation loss
  uint64_t seed = 0;
  // Regression fits (f, Gaussian g, probes): their arithmetic. The mixture's, the
  // adaptation's and flow matching's objectives run in float64 whatever this says, and
  // their records say float64 (HabitTraining::ToJson, AdaptationOptions::ToJson).
  Precision precision = Precision::kFloat32;
  // Columns of a minibatch one task evaluates; blocks run in parallel and their gradients
  // are summed in block order. Results depend on it only through rounding (the order of
  // a sum), never on the thread count.
  int block_columns = 128;
  // Data-parallel training over MPI ranks (hpn-mpi's train commands set it): each rank
  // evaluates its share of every minibatch (ShareOf) and the shares' losses and gradients
  // are summed over the ranks before the Adam step, so every rank holds the same
  // parameters, those of one process up to the order of the sums. Null: this process
  // alone. Every rank must call with the same data and options, from the thread that
  // installed the ranks (habit sets then train their networks one after another).
  const JobRanks* ranks = nullptr;
  std::function<void(const TrainProgress&)> progress;  // called after every epoch

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct TrainSummary {
  int epochs_run = 0;
  int best_epoch = 0;
  bool stopped_early = false;
  double best_validation_loss = 0.0;   // NaN without a validation set
  double final_train_loss = 0.0;
  int64_t samples_processed = 0;
  double seconds = 0.0;
  std::vector<double> train_loss;      // per epoch
  std::vector<double> validation_loss; // per epoch

  nlohmann::json ToJson() const;
};

// One parameter vector's Adam moments (Kingma & Ba 2015, with AdamW's decoupled weight
// decay), in float64 or float32.
template <typename Scalar>
class BasicAdamState {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  explicit BasicAdamState(int64_t size = 0);
  // x -= lr * m_hat / (sqrt(v_hat) + epsilon) after folding in `gradient`: one pass over
  // the block, a cache-sized chunk at a time (m, v and x of a chunk updated together).
  void Step(const TrainOptions& options, double learning_rate, const Vector& gradient, Vector* x);

 private:
  Vector m_, v_;
  int64_t step_ = 0;
};
extern template class BasicAdamState<float>;
extern template class BasicAdamState<double>;

// The learning rate of step `step` (0-based) of a run of `total_steps`: cosine decay from
// options.learning_rate to options.learning_rate * options.final_learning_rate_fraction
// (a fraction of 1 holds it constant); past the run's end it stays at the final rate.
double CosineLearningRate(const TrainOptions& options, int64_t step, int64_t total_steps);

// The optimiser every hpn training loop steps -- MinimizeWithAdam, flow matching, the
// pixel models and the flow's interface fit: one Adam state per parameter block and the
// cosine schedule, so a trainer writes only its loss and gradients.
//
//   BasicAdam<float> adam(options, {w.size(), b.size()}, total_steps);
//   adam.Step({{&dw, &w}, {&db, frozen ? nullptr : &b}});   // a null block is held fixed
template <typename Scalar>
class BasicAdam {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  struct Block {
    const Vector* gradient = nullptr;
    Vector* values = nullptr;  // null: the block is held fixed this step
  };
  BasicAdam(const TrainOptions& options, const std::vector<int64_t>& block_sizes, int64_t total_steps);

  // One step at the schedule's learning rate: blocks[b] is block b of the constructor's list.
  void Step(const std::vector<Block>& blocks);
  int64_t steps_taken() const { return step_; }

 private:
  TrainOptions options_;
  std::vector<BasicAdamState<Scalar>> states_;
  int64_t total_steps_ = 0, step_ = 0;
};
using Adam = BasicAdam<double>;
extern template class BasicAdam<float>;
extern template class BasicAdam<double>;

// What is minimised: the mean loss of a minibatch and its gradient.
template <typename Scalar>
class BasicObjective {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  virtual ~BasicObjective() = default;
  // Mean loss over the training samples `batch` (indices into [0, num_samples)); adds
  // d loss / d block to gradients[b] (pre-sized, zeroed by the caller).
  virtual double Evaluate(const std::vector<int64_t>& batch, std::vector<Vector>* gradients) = 0;
  // One rank's share batch[first, first + count) of that (count may be 0): its part of
  // the batch's mean loss, and of the gradients, so that the shares sum to
  // Evaluate(batch). The default evaluates the share as a batch of its own, weighted by
  // count / batch.size(); objectives whose samples interact (the hinge's wrong actions)
  // override it, and must draw the same on every rank whatever its share.
  virtual double EvaluateShare(const std::vector<int64_t>& batch, int64_t first, int64_t count,
                               std::vector<Vector>* gradients);
  // Loss on the validation set at the current parameters; NaN if there is none.
  virtual double ValidationLoss() = 0;
};
using Objective = BasicObjective<double>;

template <typename Scalar>
double BasicObjective<Scalar>::EvaluateShare(const std::vector<int64_t>& batch, int64_t first, int64_t count,
                                             std::vector<Vector>* gradients) {
  if (count == 0) return 0.0;  // a rank with no column of this batch
  const std::vector<int64_t> share(batch.begin() + first, batch.begin() + first + count);
  const double weight = static_cast<double>(count) / static_cast<double>(batch.size());
  const double loss = Evaluate(share, gradients);  // the gradients were zero before it
  for (Vector& g : *gradients) g *= static_cast<Scalar>(weight);
  return loss * weight;
}

// Minimises `objective` over the non-constant blocks. With a validation set, the
// parameters end at the epoch of the best validation loss. Throws std::invalid_argument
// for bad options, no samples, or a block that is null.
template <typename Scalar>
TrainSummary MinimizeWithAdam(const std::vector<BasicParameterBlock<Scalar>>& blocks, int64_t num_samples,
                              BasicObjective<Scalar>& objective, const TrainOptions& options);
extern template TrainSummary MinimizeWithAdam<float>(const std::vector<BasicParameterBlock<float>>&, int64_t,
                                                     BasicObjective<float>&, const TrainOptions&);
extern template TrainSummary MinimizeWithAdam<double>(const std::vector<BasicParameterBlock<double>>&, int64_t,
                                                      BasicObjective<double>&, const TrainOptions&);

}  // namespace hpn::models

#endif  // HPN_MODELS_TRAINER_H_
