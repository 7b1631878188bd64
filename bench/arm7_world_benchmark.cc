// World generation speed: transitions per second for the arm7 world, and the time to
// generate the default corpus (target: under 2 s).
#include <benchmark/benchmark.h>

#include "hpn/models/arm7/arm7_world.h"

namespace {

void BM_GenerateDefaultCorpus(benchmark::State& state) {
  const hpn::models::Arm7Options options;
  int64_t transitions = 0;
  uint64_t seed = 0;
  for (auto _ : state) {
    hpn::Dataset d = hpn::models::GenerateArm7(options, seed++);
    transitions += d.num_transitions();
    benchmark::DoNotOptimize(d.episodes.data());
  }
  state.counters["transitions_per_second"] =
      benchmark::Counter(static_cast<double>(transitions), benchmark::Counter::kIsRate);
  state.counters["transitions"] = static_cast<double>(transitions) / state.iterations();
}
BENCHMARK(BM_GenerateDefaultCorpus)->Unit(benchmark::kMillisecond);

void BM_Arm7DynamicsStep(benchmark::State& state) {
  const hpn::models::Arm7Dynamics f;
  std::mt19937_64 rng(0);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(7), a = Eigen::VectorXd::Constant(7, 0.3);
  z[3] = -1.0;
  z[5] = 1.0;
  for (auto _ : state) {
    Eigen::VectorXd next = f.Step(z, a, rng);
    benchmark::DoNotOptimize(next.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Arm7DynamicsStep);

}  // namespace
