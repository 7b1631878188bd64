// Time per exact OT plan (LEMON network simplex, squared Euclidean cost, uniform weights)
// between two 2-D standard normal samples of size n, as ../shared/peers/perf_ot.py times
// POT's ot.emd on the same machine.
#include <benchmark/benchmark.h>

#include "hpn/models/optimal_transport.h"
#include "hpn/rng.h"

namespace {

void BM_ExactOtPlan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(0);
  const Eigen::MatrixXd x0 = Eigen::MatrixXd::NullaryExpr(2, n, [&] { return hpn::StandardNormal(rng); });
  const Eigen::MatrixXd x1 = Eigen::MatrixXd::NullaryExpr(2, n, [&] { return hpn::StandardNormal(rng); });
  for (auto _ : state) {
    const hpn::models::OtPlan plan = hpn::models::ExactOtPlan(x0, x1);
    benchmark::DoNotOptimize(plan.cost);
  }
}
BENCHMARK(BM_ExactOtPlan)->ArgName("n")->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);

}  // namespace
