// Training throughput: samples per second of Adam on the residual dynamics model of the
// protocol's size (f 14 -> 256 -> 256 -> 7, tanh, batch 256) on the default arm7 corpus,
// validation and noise fit included. Compare with bench/peers/train_dynamics_torch.py,
// the same loop in PyTorch, run on the same machine.
#include <benchmark/benchmark.h>

#include "hpn/models/arm7_world.h"
#include "hpn/models/model_training.h"

namespace {

void BM_TrainResidualDynamics(benchmark::State& state) {
  const hpn::Dataset data = hpn::models::GenerateArm7(hpn::models::Arm7Options{}, 0);
  hpn::models::DynamicsTraining training;
  training.train.epochs = 2;
  training.train.batch_size = 256;
  training.train.patience = 100;
  const hpn::models::DynamicsSpec spec{hpn::models::DynamicsKind::kResidual,
                                       {static_cast<int>(state.range(0)),
                                        static_cast<int>(state.range(0))}};
  int64_t samples = 0;
  for (auto _ : state) {
    const hpn::models::DynamicsFit fit = hpn::models::FitDynamicsModel(data, spec, training);
    samples += fit.summary.samples_processed;
    benchmark::DoNotOptimize(fit.validation_mse);
  }
  state.counters["samples_per_second"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrainResidualDynamics)->ArgName("hidden")->Arg(256)->Arg(64)
    ->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
