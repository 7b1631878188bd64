// Time per exact OT plan (squared Euclidean cost, uniform weights) between two 2-D
// standard normal samples of size n, as the POT peer program (README, "Speed") times ot.emd on
// the same machine: hpn's default solver for n = m (the assignment solver) beside LEMON's
// network simplex, and the Sinkhorn approximation.
#include <benchmark/benchmark.h>

#include "hpn/models/flows/optimal_transport.h"
#include "hpn/rng.h"

namespace {

Eigen::MatrixXd Normal(int n, std::mt19937_64& rng) {
  return Eigen::MatrixXd::NullaryExpr(2, n, [&] { return hpn::StandardNormal(rng); });
}

void BM_ExactOtPlan(benchmark::State& state, hpn::models::OtSolver solver) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(0);
  const Eigen::MatrixXd x0 = Normal(n, rng), x1 = Normal(n, rng);
  for (auto _ : state) {
    const hpn::models::OtPlan plan = hpn::models::ExactOtPlan(x0, x1, solver);
    benchmark::DoNotOptimize(plan.cost);
  }
}
BENCHMARK_CAPTURE(BM_ExactOtPlan, assignment, hpn::models::OtSolver::kAssignment)
    ->ArgName("n")->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ExactOtPlan, network_simplex, hpn::models::OtSolver::kNetworkSimplex)
    ->ArgName("n")->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);

void BM_SinkhornPlan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(0);
  const Eigen::MatrixXd x0 = Normal(n, rng), x1 = Normal(n, rng);
  for (auto _ : state) {
    const hpn::models::OtPlan plan = hpn::models::SinkhornPlan(x0, x1);
    benchmark::DoNotOptimize(plan.cost);
  }
}
BENCHMARK(BM_SinkhornPlan)->ArgName("n")->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

}  // namespace
