// The stack world's costs: MuJoCo control steps (25 substeps each), generating a corpus,
// and closed-loop episodes under the scripted operator.
#include <benchmark/benchmark.h>

#include "hpn/models/stack/stack_world.h"

namespace {

using hpn::models::StackPhysics;

void BM_StackControlStep(benchmark::State& state) {
  StackPhysics f;
  const hpn::models::StackWorld world = hpn::models::MakeStackWorld({}, 0);
  std::mt19937_64 rng(0);
  hpn::models::StartEpisode(world, 0, f, rng);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(StackPhysics::kActionDim);
  a[0] = 0.1;
  a[StackPhysics::kJoints] = 1.0;
  for (auto _ : state) {
    a[0] = -a[0];
    f.Step(a, &rng);
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["control_steps/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["substeps/s"] = benchmark::Counter(state.iterations() * f.substeps(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StackControlStep);

// Episodes run in parallel over the machine's cores.
void BM_GenerateStack(benchmark::State& state) {
  hpn::models::StackOptions o;
  o.episodes_per_operator_task = static_cast<int>(state.range(0));
  int64_t transitions = 0;
  for (auto _ : state) {
    const hpn::Dataset d = hpn::models::GenerateStack(o, 0);
    transitions += d.num_transitions();
  }
  state.counters["transitions/s"] = benchmark::Counter(static_cast<double>(transitions), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GenerateStack)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ClosedLoopEpisode(benchmark::State& state) {
  const hpn::models::StackWorld world = hpn::models::MakeStackWorld({}, 0);
  int64_t id = 0;
  for (auto _ : state) {
    const hpn::Episode e = hpn::models::ClosedLoopEpisode(
        world, 100000 + id, static_cast<int>(id % 4), hpn::models::ScriptedStackController(world, 0, id));
    benchmark::DoNotOptimize(e.success);
    ++id;
  }
  state.counters["episodes/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopEpisode)->Unit(benchmark::kMillisecond);

}  // namespace
