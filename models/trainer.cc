#include "hpn/models/trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

void TrainOptions::Validate() const {
  constexpr const char* kFunction = "TrainOptions::Validate";
  hpn::internal::CheckPositive(kFunction, "epochs", epochs);
  hpn::internal::CheckPositive(kFunction, "batch_size", batch_size);
  hpn::internal::CheckPositive(kFunction, "learning_rate", learning_rate);
  hpn::internal::CheckInRange(kFunction, "final_learning_rate_fraction",
                              final_learning_rate_fraction, 0.0, 1.0);
  hpn::internal::CheckInRange(kFunction, "beta1", beta1, 0.0, 0.999999);
  hpn::internal::CheckInRange(kFunction, "beta2", beta2, 0.0, 0.99999999);
  hpn::internal::CheckPositive(kFunction, "epsilon", epsilon);
  hpn::internal::CheckNonNegative(kFunction, "weight_decay", weight_decay);
  hpn::internal::CheckInRange(kFunction, "validation_fraction", validation_fraction, 0.0, 0.9);
  hpn::internal::CheckPositive(kFunction, "patience", patience);
}

nlohmann::json TrainOptions::ToJson() const {
  return {{"optimizer", "adam"},
          {"epochs", epochs},
          {"batch_size", batch_size},
          {"learning_rate", learning_rate},
          {"final_learning_rate_fraction", final_learning_rate_fraction},
          {"beta1", beta1},
          {"beta2", beta2},
          {"epsilon", epsilon},
          {"weight_decay", weight_decay},
          {"validation_fraction", validation_fraction},
          {"patience", patience},
          {"seed", seed}};
}

nlohmann::json TrainSummary::ToJson() const {
  auto finite_or_null = [](double x) -> nlohmann::json {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  nlohmann::json validation = nlohmann::json::array();
  for (double v : validation_loss) validation.push_back(finite_or_null(v));
  return {{"epochs_run", epochs_run},
          {"best_epoch", best_epoch},
          {"stopped_early", stopped_early},
          {"best_validation_loss", finite_or_null(best_validation_loss)},
          {"final_train_loss", final_train_loss},
          {"samples_processed", samples_processed},
          {"train_loss", train_loss},
          {"validation_loss", validation}};
}

template <typename Scalar>
BasicAdamState<Scalar>::BasicAdamState(int64_t size) : m_(Vector::Zero(size)), v_(Vector::Zero(size)) {}

template <typename Scalar>
void BasicAdamState<Scalar>::Step(const TrainOptions& options, double learning_rate, const Vector& gradient, Vector* x) {
  ++step_;
  const Scalar beta1(options.beta1), beta2(options.beta2);
  const Scalar correction1 = static_cast<Scalar>(1.0 - std::pow(options.beta1, static_cast<double>(step_)));
  const Scalar correction2 = static_cast<Scalar>(1.0 - std::pow(options.beta2, static_cast<double>(step_)));
  m_ = beta1 * m_ + (Scalar(1) - beta1) * gradient;
  v_ = beta2 * v_ + (Scalar(1) - beta2) * gradient.cwiseAbs2();
  if (options.weight_decay > 0.0) *x *= static_cast<Scalar>(1.0 - learning_rate * options.weight_decay);
  // The float64 expression is the one every stored figure was trained with: keep its order.
  x->array() -= static_cast<Scalar>(learning_rate) * (m_.array() / correction1) /
                ((v_.array() / correction2).sqrt() + static_cast<Scalar>(options.epsilon));
}

template class BasicAdamState<float>;
template class BasicAdamState<double>;

TrainSummary MinimizeWithAdam(const std::vector<ParameterBlock>& blocks, int64_t num_samples,
                              Objective& objective, const TrainOptions& options) {
  constexpr const char* kFunction = "MinimizeWithAdam";
  options.Validate();
  if (num_samples <= 0) {
    hpn::internal::ThrowInvalidArgument(kFunction, "there are no training samples.");
  }
  for (const ParameterBlock& b : blocks) {
    if (b.values == nullptr) hpn::internal::ThrowInvalidArgument(kFunction, "a block is null.");
  }
  const auto start = std::chrono::steady_clock::now();
  const size_t num_blocks = blocks.size();
  std::vector<AdamState> adam;
  std::vector<Eigen::VectorXd> gradients(num_blocks), best(num_blocks);
  for (size_t b = 0; b < num_blocks; ++b) {
    adam.emplace_back(blocks[b].values->size());
    gradients[b] = Eigen::VectorXd::Zero(blocks[b].values->size());
    best[b] = *blocks[b].values;
  }

  std::mt19937_64 rng(options.seed);
  std::vector<int64_t> order(num_samples);
  std::iota(order.begin(), order.end(), 0);
  std::vector<int64_t> batch;
  TrainSummary summary;
  summary.best_validation_loss = std::numeric_limits<double>::quiet_NaN();
  int64_t step = 0;
  int epochs_without_improvement = 0;
  const int64_t batches_per_epoch = (num_samples + options.batch_size - 1) / options.batch_size;
  const int64_t total_steps = batches_per_epoch * options.epochs;

  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    Shuffle(order, rng);
    double loss_sum = 0.0;
    for (int64_t first = 0; first < num_samples; first += options.batch_size) {
      const int64_t last = std::min<int64_t>(first + options.batch_size, num_samples);
      batch.assign(order.begin() + first, order.begin() + last);
      for (auto& g : gradients) g.setZero();
      const double loss = objective.Evaluate(batch, &gradients);
      if (!std::isfinite(loss)) {
        hpn::internal::ThrowDomainError(kFunction, "the training loss became " +
                                                       hpn::internal::FormatValue(loss) +
                                                       " at epoch " + std::to_string(epoch + 1) +
                                                       "; lower the learning rate.");
      }
      loss_sum += loss * static_cast<double>(batch.size());
      ++step;
      // Cosine decay from lr to lr * final_fraction over the whole run.
      const double progress = static_cast<double>(step - 1) / std::max<int64_t>(total_steps - 1, 1);
      const double lr = options.learning_rate *
                        (options.final_learning_rate_fraction +
                         (1.0 - options.final_learning_rate_fraction) * 0.5 *
                             (1.0 + std::cos(std::numbers::pi * progress)));
      for (size_t b = 0; b < num_blocks; ++b) {
        if (!blocks[b].constant) adam[b].Step(options, lr, gradients[b], blocks[b].values);
      }
    }
    summary.samples_processed += num_samples;
    const double train_loss = loss_sum / static_cast<double>(num_samples);
    const double validation_loss = objective.ValidationLoss();
    summary.train_loss.push_back(train_loss);
    summary.validation_loss.push_back(validation_loss);
    summary.epochs_run = epoch + 1;
    summary.final_train_loss = train_loss;
    if (std::isfinite(validation_loss)) {
      if (!(validation_loss >= summary.best_validation_loss)) {  // NaN-safe "better"
        summary.best_validation_loss = validation_loss;
        summary.best_epoch = epoch + 1;
        epochs_without_improvement = 0;
        for (size_t b = 0; b < num_blocks; ++b) best[b] = *blocks[b].values;
      } else {
        ++epochs_without_improvement;
      }
    } else {
      summary.best_epoch = epoch + 1;
    }
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.progress) {
      options.progress({epoch + 1, options.epochs, train_loss, validation_loss, summary.seconds});
    }
    if (epochs_without_improvement >= options.patience) {
      summary.stopped_early = true;
      break;
    }
  }
  if (std::isfinite(summary.best_validation_loss)) {
    for (size_t b = 0; b < num_blocks; ++b) *blocks[b].values = best[b];
  }
  return summary;
}

}  // namespace hpn::models
