#include "hpn/models/networks/trainer.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <tbb/parallel_for.h>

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
  hpn::internal::CheckPositive(kFunction, "block_columns", block_columns);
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
          {"seed", seed},
          {"precision", ToString(precision)},
          {"block_columns", block_columns},
          {"ranks", ranks != nullptr ? ranks->size() : 1}};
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
  const Scalar lr = static_cast<Scalar>(learning_rate), epsilon = static_cast<Scalar>(options.epsilon);
  const Scalar decay = static_cast<Scalar>(1.0 - learning_rate * options.weight_decay);
  const bool decays = options.weight_decay > 0.0;
  // A chunk of 512 values (three 4 KiB blocks in float64) stays in L1 while its m, v and
  // x are updated, where three whole-vector passes would stream the block three times.
  // The update is elementwise, so chunks may run on any thread in any order.
  constexpr Eigen::Index kChunk = 512;
  const Eigen::Index size = x->size(), chunks = (size + kChunk - 1) / kChunk;
  auto update = [&](Eigen::Index chunk) {
    const Eigen::Index first = chunk * kChunk, n = std::min(kChunk, size - first);
    auto m = m_.segment(first, n).array();
    auto v = v_.segment(first, n).array();
    auto xs = x->segment(first, n).array();
    const auto g = gradient.segment(first, n).array();
    m = beta1 * m + (Scalar(1) - beta1) * g;
    v = beta2 * v + (Scalar(1) - beta2) * g.square();
    if (decays) xs *= decay;
    xs -= lr * (m / correction1) / ((v / correction2).sqrt() + epsilon);
  };
  if (chunks >= 32) {  // big enough to pay for waking a second thread
    tbb::parallel_for(Eigen::Index{0}, chunks, update);
  } else {
    for (Eigen::Index c = 0; c < chunks; ++c) update(c);
  }
}

template class BasicAdamState<float>;
template class BasicAdamState<double>;

double CosineLearningRate(const TrainOptions& options, int64_t step, int64_t total_steps) {
  // Past the run's end the rate stays at its final value.
  const double progress =
      std::min(static_cast<double>(step) / static_cast<double>(std::max<int64_t>(total_steps - 1, 1)), 1.0);
  return options.learning_rate * (options.final_learning_rate_fraction +
                                  (1.0 - options.final_learning_rate_fraction) * 0.5 *
                                      (1.0 + std::cos(std::numbers::pi * progress)));
}

template <typename Scalar>
BasicAdam<Scalar>::BasicAdam(const TrainOptions& options, const std::vector<int64_t>& block_sizes,
                             int64_t total_steps)
    : options_(options), total_steps_(total_steps) {
  options_.progress = nullptr;  // the optimiser reads the numbers only
  for (const int64_t size : block_sizes) states_.emplace_back(size);
}

template <typename Scalar>
void BasicAdam<Scalar>::Step(const std::vector<Block>& blocks) {
  hpn::internal::CheckSizeMatch("BasicAdam::Step", "blocks", blocks.size(), "the optimiser's blocks", states_.size());
  const double lr = CosineLearningRate(options_, step_, total_steps_);
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].values == nullptr) continue;
    if (blocks[b].gradient == nullptr || blocks[b].gradient->size() != blocks[b].values->size()) {
      hpn::internal::ThrowInvalidArgument("BasicAdam::Step", "block " + std::to_string(b) +
                                                                  "'s gradient is missing or not the size of its values.");
    }
    states_[b].Step(options_, lr, *blocks[b].gradient, blocks[b].values);
  }
  ++step_;
}

template class BasicAdam<float>;
template class BasicAdam<double>;

namespace {

// This rank's share of the minibatch, then the shares' sum over the ranks: gradients
// (`parts` views them) and loss travel in one collective.
template <typename Scalar>
double EvaluateOverRanks(const JobRanks& ranks, BasicObjective<Scalar>& objective, const std::vector<int64_t>& batch,
                         std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>* gradients,
                         const std::vector<std::span<Scalar>>& parts, std::vector<Scalar>* reduced) {
  const RankShare share = ShareOf(static_cast<int64_t>(batch.size()), ranks.rank(), ranks.size());
  // Called with an empty share too: an objective's own draws (the hinge's permutation)
  // must advance on every rank alike.
  const double loss = objective.EvaluateShare(batch, share.first, share.count, gradients);
  return SumPartsAndLoss(ranks, parts, loss, reduced);
}

}  // namespace

template <typename Scalar>
TrainSummary MinimizeWithAdam(const std::vector<BasicParameterBlock<Scalar>>& blocks, int64_t num_samples,
                              BasicObjective<Scalar>& objective, const TrainOptions& options) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  constexpr const char* kFunction = "MinimizeWithAdam";
  options.Validate();
  if (num_samples <= 0) {
    hpn::internal::ThrowInvalidArgument(kFunction, "there are no training samples.");
  }
  for (const auto& b : blocks) {
    if (b.values == nullptr) hpn::internal::ThrowInvalidArgument(kFunction, "a block is null.");
  }
  const auto start = std::chrono::steady_clock::now();
  const size_t num_blocks = blocks.size();
  std::vector<Vector> gradients(num_blocks), best(num_blocks);
  std::vector<int64_t> sizes;
  std::vector<typename BasicAdam<Scalar>::Block> steps;  // what each Adam step moves
  for (size_t b = 0; b < num_blocks; ++b) {
    gradients[b] = Vector::Zero(blocks[b].values->size());
    best[b] = *blocks[b].values;
    sizes.push_back(blocks[b].values->size());
    steps.push_back({&gradients[b], blocks[b].constant ? nullptr : blocks[b].values});
  }

  std::mt19937_64 rng(options.seed);
  std::vector<int64_t> order(num_samples);
  std::iota(order.begin(), order.end(), 0);
  std::vector<int64_t> batch;
  batch.reserve(options.batch_size);
  const JobRanks& ranks = options.ranks != nullptr ? *options.ranks : SingleProcessRanks();
  std::vector<std::span<Scalar>> parts;  // the gradients, which never reallocate
  for (auto& g : gradients) parts.emplace_back(g.data(), static_cast<size_t>(g.size()));
  std::vector<Scalar> reduced;
  TrainSummary summary;
  summary.best_validation_loss = std::numeric_limits<double>::quiet_NaN();
  int epochs_without_improvement = 0;
  const int64_t batches_per_epoch = (num_samples + options.batch_size - 1) / options.batch_size;
  BasicAdam<Scalar> adam(options, sizes, batches_per_epoch * options.epochs);

  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    Shuffle(order, rng);
    double loss_sum = 0.0;
    for (int64_t first = 0; first < num_samples; first += options.batch_size) {
      const int64_t last = std::min<int64_t>(first + options.batch_size, num_samples);
      batch.assign(order.begin() + first, order.begin() + last);
      for (auto& g : gradients) g.setZero();
      const double loss = ranks.size() > 1 ? EvaluateOverRanks(ranks, objective, batch, &gradients, parts, &reduced)
                                           : objective.Evaluate(batch, &gradients);
      if (!std::isfinite(loss)) {
        hpn::internal::ThrowDomainError(kFunction, "the training loss became " +
                                                       hpn::internal::FormatValue(loss) +
                                                       " at epoch " + std::to_string(epoch + 1) +
                                                       "; lower the learning rate.");
      }
      loss_sum += loss * static_cast<double>(batch.size());
      adam.Step(steps);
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

template TrainSummary MinimizeWithAdam<float>(const std::vector<BasicParameterBlock<float>>&, int64_t,
                                              BasicObjective<float>&, const TrainOptions&);
template TrainSummary MinimizeWithAdam<double>(const std::vector<BasicParameterBlock<double>>&, int64_t,
                                               BasicObjective<double>&, const TrainOptions&);

}  // namespace hpn::models
