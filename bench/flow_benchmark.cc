// Flows (docs/method.md §5), beside two peer programs (README, "Speed"): a PyTorch + POT
// OT-CFM training loop and a SciPy solve_ivp sampler of a small MLP field:
//   * BM_FlowTraining: iterations per second of flow matching on 8 Gaussians -> two moons
//     with the public OT-CFM reference's settings (MLP [x, t] -> 64 -> 64 -> 64 -> 2, SELU,
//     batch 256, Adam 1e-3, sigma 0.1), as the PyTorch peer times its loop;
//   * BM_FlowSampling: 2000 particles (4000 states) of the SciPy peer's field (MLP [x (2),
//     t, c (4)] -> 64 -> 64 -> 2, tanh, random weights) integrated from t = 0 to 1 by
//     CVODE at rtol = atol = 1e-5, as the peer times SciPy's RK45; NFE is a counter.
#include <benchmark/benchmark.h>

#include "hpn/ode/cvode_integrator.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/flows/toy_distributions.h"
#include "hpn/rng.h"

namespace {

void BM_FlowTraining(benchmark::State& state, hpn::models::FlowMatchingMethod method) {
  std::mt19937_64 rng(0);
  hpn::models::VelocityField field({2, 0, {64, 64, 64}, hpn::models::Activation::kSelu}, rng);
  hpn::models::ToyFlowData data(hpn::models::ToyDistribution::kEightGaussians, hpn::models::ToyDistribution::kMoons);
  hpn::models::FlowMatchingOptions options;
  options.method = method;
  options.iterations = 200;
  double plan_seconds = 0.0;
  int64_t iterations = 0;
  for (auto _ : state) {
    const hpn::models::FlowMatchingSummary s = hpn::models::TrainFlowMatching(&field, data, options);
    plan_seconds += s.plan_seconds;
    iterations += s.iterations;
  }
  state.counters["iterations_per_second"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
  state.counters["plan_ms"] = 1e3 * plan_seconds / static_cast<double>(iterations);
}
BENCHMARK_CAPTURE(BM_FlowTraining, icfm, hpn::models::FlowMatchingMethod::kIcfm)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FlowTraining, otcfm, hpn::models::FlowMatchingMethod::kOtcfm)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FlowSampling(benchmark::State& state, hpn::ode::OdeMethod method) {
  constexpr int kParticles = 2000, kConditionDim = 4;
  std::mt19937_64 rng(0);
  hpn::models::VelocityField field({2, kConditionDim, {64, 64}, hpn::models::Activation::kTanh}, rng);
  const Eigen::MatrixXd x0 = Eigen::MatrixXd::NullaryExpr(2, kParticles, [&] { return hpn::StandardNormal(rng); });
  const Eigen::MatrixXd c =
      Eigen::MatrixXd::NullaryExpr(kConditionDim, kParticles, [&] { return hpn::StandardNormal(rng); });
  const hpn::ode::CvodeIntegrator ode({method, 1e-5, 1e-5});
  hpn::models::VelocityField::Workspace ws;
  long nfe = 0;
  for (auto _ : state) {
    Eigen::MatrixXd x = x0;
    const auto summary = ode.Integrate(
        [&](double t, const Eigen::Ref<const Eigen::MatrixXd>& xs, Eigen::Ref<Eigen::MatrixXd> v) {
          field.EvaluateBatch(t, xs, c, v, &ws);
        },
        &x, 0.0, 1.0);
    nfe = summary.rhs_evaluations;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["nfe"] = static_cast<double>(nfe);
}
BENCHMARK_CAPTURE(BM_FlowSampling, adams, hpn::ode::OdeMethod::kAdams)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FlowSampling, bdf_gmres, hpn::ode::OdeMethod::kBdf)->Unit(benchmark::kMillisecond);

}  // namespace
