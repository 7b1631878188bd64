// hpn/models/trainer.h: minibatch Adam over parameter blocks, with a validation split,
// early stopping and a cosine learning-rate schedule.
//
// A model's parameters are blocks (one per network). A block marked constant is held
// fixed -- the same idea as Ceres' SetParameterBlockConstant -- which is how the
// adaptation regimes freeze f* without a second training loop (docs/method.md §4).
//
// The loop is deterministic for a seed: the minibatch order comes from
// std::mt19937_64(seed), Eigen runs single-threaded, and nothing else draws.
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

namespace hpn::models {

struct ParameterBlock {
  Eigen::VectorXd* values = nullptr;
  bool constant = false;
};

struct TrainProgress {
  int epoch = 0;           // 1-based, just finished
  int num_epochs = 0;
  double train_loss = 0.0;
  double validation_loss = 0.0;  // NaN without a validation set
  double seconds = 0.0;          // since training began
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
// decay): the update every hpn training loop shares, in float64 or float32.
template <typename Scalar>
class BasicAdamState {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  explicit BasicAdamState(int64_t size = 0);
  // x -= lr * m_hat / (sqrt(v_hat) + epsilon) after folding in `gradient`.
  void Step(const TrainOptions& options, double learning_rate, const Vector& gradient, Vector* x);

 private:
  Vector m_, v_;
  int64_t step_ = 0;
};
using AdamState = BasicAdamState<double>;
extern template class BasicAdamState<float>;
extern template class BasicAdamState<double>;

// What is minimised: the mean loss of a minibatch and its gradient.
class Objective {
 public:
  virtual ~Objective() = default;
  // Mean loss over the training samples `batch` (indices into [0, num_samples)); adds
  // d loss / d block to gradients[b] (pre-sized, zeroed by the caller).
  virtual double Evaluate(const std::vector<int64_t>& batch,
                          std::vector<Eigen::VectorXd>* gradients) = 0;
  // Loss on the validation set at the current parameters; NaN if there is none.
  virtual double ValidationLoss() = 0;
};

// Minimises `objective` over the non-constant blocks. With a validation set, the
// parameters end at the epoch of the best validation loss. Throws std::invalid_argument
// for bad options, no samples, or a block that is null.
TrainSummary MinimizeWithAdam(const std::vector<ParameterBlock>& blocks, int64_t num_samples,
                              Objective& objective, const TrainOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_TRAINER_H_
