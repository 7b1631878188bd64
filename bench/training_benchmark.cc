// Training throughput on the default arm7 corpus, validation and noise fit included:
//   * BM_TrainResidualDynamics: samples per second of Adam on f (14 -> hidden -> hidden -> 7,
//     tanh, batch 256), per precision and thread count. Its peer is
//     bench/peers/train_dynamics_torch.py, the same loop in PyTorch.
//   * BM_TrainHabitSet: the K = 8 per-operator habit networks (14 -> 64 -> 64 -> 7), trained
//     one per thread; samples per second over all of them.
//   * BM_TrainingGemms: the same-run ceiling, the GEMMs of one f training step (forward
//     W h, backward delta h^T and W^T delta, per layer) and nothing else, on the same
//     column blocks and threads; training's rate over this one is the share of the GEMM rate.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <tbb/parallel_for.h>

#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/model_training.h"
#include "hpn/threads.h"

namespace {

using hpn::Precision;

Precision PrecisionOf(int64_t bits) { return bits == 32 ? Precision::kFloat32 : Precision::kFloat64; }

const hpn::Dataset& Corpus() {
  static const hpn::Dataset data = hpn::models::GenerateArm7(hpn::models::Arm7Options{}, 0);
  return data;
}

// Args: hidden width, precision bits (32 or 64), threads.
void BM_TrainResidualDynamics(benchmark::State& state) {
  const hpn::ThreadLimit threads(static_cast<int>(state.range(2)));
  hpn::models::DynamicsTraining training;
  training.train.epochs = 2;
  training.train.batch_size = 256;
  training.train.patience = 100;
  training.train.precision = PrecisionOf(state.range(1));
  const int hidden = static_cast<int>(state.range(0));
  const hpn::models::DynamicsSpec spec{hpn::models::DynamicsKind::kResidual, {hidden, hidden}};
  int64_t samples = 0;
  double loop_seconds = 0.0;
  for (auto _ : state) {
    const hpn::models::DynamicsFit fit = hpn::models::FitDynamicsModel(Corpus(), spec, training);
    samples += fit.summary.samples_processed;
    loop_seconds += fit.summary.seconds;
    benchmark::DoNotOptimize(fit.validation_mse);
  }
  // The whole fit (split, normalisers, validation, noise) and the Adam loop alone, which
  // is what the PyTorch peer times.
  state.counters["samples_per_second"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
  state.counters["loop_samples_per_second"] = static_cast<double>(samples) / loop_seconds;
}
BENCHMARK(BM_TrainResidualDynamics)
    ->ArgNames({"hidden", "bits", "threads"})
    ->Args({256, 32, 2})->Args({256, 32, 1})->Args({256, 64, 2})->Args({256, 64, 1})->Args({64, 32, 2})
    ->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// Args: precision bits, threads.
void BM_TrainHabitSet(benchmark::State& state) {
  const hpn::ThreadLimit threads(static_cast<int>(state.range(1)));
  hpn::models::HabitTraining training;
  training.train.epochs = 2;
  training.train.batch_size = 256;
  training.train.patience = 100;
  training.train.precision = PrecisionOf(state.range(0));
  hpn::models::HabitSpec spec;
  spec.hidden = {64, 64};
  int64_t samples = 0;
  for (auto _ : state) {
    const hpn::models::HabitFit fit = hpn::models::FitHabitModel(Corpus(), spec, training);
    for (const auto& s : fit.summaries) samples += s.samples_processed;
    benchmark::DoNotOptimize(fit.model);
  }
  state.counters["samples_per_second"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrainHabitSet)
    ->ArgNames({"bits", "threads"})
    ->Args({32, 2})->Args({32, 1})->Args({64, 2})
    ->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// Args: hidden width, precision bits, threads. One "sample" is one column of the batch.
template <typename Scalar>
void TrainingGemms(benchmark::State& state) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const hpn::ThreadLimit threads(static_cast<int>(state.range(2)));
  const int hidden = static_cast<int>(state.range(0)), batch = 256, block = 128;
  const std::vector<int> widths = {14, hidden, hidden, 7};
  const int blocks = batch / block;
  struct Buffers {
    std::vector<Matrix> h, delta, grad;
  };
  std::vector<Buffers> buffers(blocks);
  std::vector<Matrix> weights;
  for (size_t l = 0; l + 1 < widths.size(); ++l) weights.push_back(Matrix::Random(widths[l + 1], widths[l]));
  for (Buffers& b : buffers) {
    for (size_t l = 0; l < widths.size(); ++l) b.h.push_back(Matrix::Random(widths[l], block));
    for (size_t l = 0; l + 1 < widths.size(); ++l) {
      b.delta.push_back(Matrix::Random(widths[l + 1], block));
      b.grad.push_back(Matrix::Zero(widths[l + 1], widths[l]));
    }
  }
  for (auto _ : state) {
    tbb::parallel_for(0, blocks, [&](int k) {
      Buffers& b = buffers[k];
      for (size_t l = 0; l < weights.size(); ++l) b.h[l + 1].noalias() = weights[l] * b.h[l];
      for (size_t l = weights.size(); l-- > 0;) {
        b.grad[l].noalias() += b.delta[l] * b.h[l].transpose();
        if (l > 0) b.delta[l - 1].noalias() = weights[l].transpose() * b.delta[l];
      }
    });
    benchmark::ClobberMemory();
  }
  double flop = 0;
  for (size_t l = 0; l + 1 < widths.size(); ++l) flop += 2.0 * widths[l] * widths[l + 1] * batch * (l > 0 ? 3 : 2);
  state.counters["samples_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * batch, benchmark::Counter::kIsRate);
  state.counters["gflops"] = benchmark::Counter(static_cast<double>(state.iterations()) * flop * 1e-9,
                                                benchmark::Counter::kIsRate);
}
void BM_TrainingGemms(benchmark::State& state) {
  if (state.range(1) == 32) {
    TrainingGemms<float>(state);
  } else {
    TrainingGemms<double>(state);
  }
}
BENCHMARK(BM_TrainingGemms)
    ->ArgNames({"hidden", "bits", "threads"})
    ->Args({256, 32, 2})->Args({256, 32, 1})->Args({256, 64, 2})
    ->UseRealTime();

}  // namespace
