// Batched MLP forward and forward+backward at the protocol's sizes, next to plain Eigen
// GEMMs of the same shapes in the same run, so the fraction of the machine's GEMM rate
// is visible. Shapes: f 14 -> 256 -> 256 -> 7 and g 14 -> 64 -> 64 -> 7 (tanh), batch
// 1024 samples, one per column. Counters: samples/s and GFLOP/s (2 * multiply-adds of
// the GEMMs; activations and biases are extra work the GEMM baseline does not do).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "hpn/models/networks/mlp.h"

namespace {

using hpn::models::Activation;
using hpn::models::Mlp;
using hpn::models::MlpSpec;
using hpn::models::MlpWorkspace;

constexpr int kBatch = 1024;

const MlpSpec& Shape(int which) {
  static const MlpSpec f{{14, 256, 256, 7}, Activation::kTanh};
  static const MlpSpec g{{14, 64, 64, 7}, Activation::kTanh};
  return which == 0 ? f : g;
}

double GemmFlopsPerSample(const MlpSpec& spec) {
  double flops = 0;
  for (int l = 0; l < spec.num_layers(); ++l) flops += 2.0 * spec.widths[l] * spec.widths[l + 1];
  return flops;
}

void SetCounters(benchmark::State& state, const MlpSpec& spec, double passes) {
  const double samples = static_cast<double>(state.iterations()) * kBatch;
  state.counters["samples_per_second"] = benchmark::Counter(samples, benchmark::Counter::kIsRate);
  state.counters["GFLOPs"] = benchmark::Counter(samples * passes * GemmFlopsPerSample(spec) * 1e-9,
                                                benchmark::Counter::kIsRate);
}

// A network of the benchmark's shape with seeded weights and a batch of random inputs.
template <typename Scalar>
struct MlpCase {
  using Matrix = typename Mlp<Scalar>::Matrix;
  explicit MlpCase(const benchmark::State& state)
      : spec(Shape(static_cast<int>(state.range(0)))), net(spec, rng), inputs(Matrix::Random(spec.input_dim(), kBatch)) {}
  const MlpSpec& spec;
  std::mt19937_64 rng{0};
  const Mlp<Scalar> net;
  const Matrix inputs;
  MlpWorkspace<Scalar> ws;
};

template <typename Scalar>
void BM_MlpForward(benchmark::State& state) {
  MlpCase<Scalar> c(state);
  for (auto _ : state) {
    c.net.ForwardBatch(c.inputs, &c.ws);
    benchmark::DoNotOptimize(c.ws.output().data());
  }
  SetCounters(state, c.spec, 1.0);
}

template <typename Scalar>
void BM_MlpForwardBackward(benchmark::State& state) {
  MlpCase<Scalar> c(state);
  const auto output_gradient = MlpCase<Scalar>::Matrix::Random(c.spec.output_dim(), kBatch).eval();
  typename Mlp<Scalar>::Vector gradient = Mlp<Scalar>::Vector::Zero(c.net.num_parameters());
  for (auto _ : state) {
    c.net.ForwardBatch(c.inputs, &c.ws);
    c.net.BackwardBatch(output_gradient, &c.ws, &gradient);
    benchmark::DoNotOptimize(gradient.data());
  }
  // Backward does two GEMMs per layer (weights and inputs), less the input GEMM of the
  // first layer: about 3 passes in all.
  SetCounters(state, c.spec, 3.0);
}

// The same layer GEMMs with no bias, activation or bookkeeping: the ceiling.
template <typename Scalar>
void BM_GemmSameShapes(benchmark::State& state) {
  const MlpSpec& spec = Shape(static_cast<int>(state.range(0)));
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::vector<Matrix> weights, activations;
  activations.push_back(Matrix::Random(spec.input_dim(), kBatch));
  for (int l = 0; l < spec.num_layers(); ++l) {
    weights.push_back(Matrix::Random(spec.widths[l + 1], spec.widths[l]));
    activations.push_back(Matrix(spec.widths[l + 1], kBatch));
  }
  for (auto _ : state) {
    for (int l = 0; l < spec.num_layers(); ++l) {
      activations[l + 1].noalias() = weights[l] * activations[l];
    }
    benchmark::DoNotOptimize(activations.back().data());
  }
  SetCounters(state, spec, 1.0);
}

void Shapes(benchmark::internal::Benchmark* b) {
  b->ArgName("shape_f0_g1")->Arg(0)->Arg(1);
}

BENCHMARK_TEMPLATE(BM_GemmSameShapes, float)->Apply(Shapes);
BENCHMARK_TEMPLATE(BM_MlpForward, float)->Apply(Shapes);
BENCHMARK_TEMPLATE(BM_MlpForwardBackward, float)->Apply(Shapes);
BENCHMARK_TEMPLATE(BM_GemmSameShapes, double)->Apply(Shapes);
BENCHMARK_TEMPLATE(BM_MlpForward, double)->Apply(Shapes);
BENCHMARK_TEMPLATE(BM_MlpForwardBackward, double)->Apply(Shapes);

}  // namespace
