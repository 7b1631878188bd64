// Reverse-scoring throughput at the sizes of the PyTorch peer program (README, "Speed"):
// state 7, action 7, command 7, f = z + MLP 14 -> 256 -> 256 -> 7, K = 8 habit MLPs
// 14 -> 64 -> 64 -> 7 (tanh), M = 64 candidates per trial. Each trial: physics and all K
// habits for its 64 candidates (one batch per network per chunk of trials), then the
// posterior of every prior and the mass on the true candidate. Chunks run in parallel
// (oneTBB). Counters: candidate evaluations/s, trials/s and effective GFLOP/s at 228,864
// GEMM FLOP per candidate evaluation (the peer's accounting), in float32 and float64.
//
// The same-run baseline BM_GemmOfTheWorkload runs only the GEMMs (f and the K habits,
// same shapes and blocking, no activations), on both threads: the fraction of the GEMM
// rate is BM_ReverseScoring's GFLOPs over its GFLOPs.
#include <benchmark/benchmark.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "hpn/inference/candidate_scorer.h"
#include "hpn/inference/posterior.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/rng.h"

namespace {

using hpn::inference::CandidateSet;

constexpr int kState = 7, kAction = 7, kCommand = 7, kOperators = 8, kCandidates = 64;
constexpr double kFlopsPerCandidate =
    2.0 * ((14 * 256 + 256 * 256 + 256 * 7) + kOperators * (14 * 64 + 64 * 64 + 64 * 7));

struct Workload {
  hpn::models::DynamicsModel f;
  hpn::models::HabitModel g;
  std::vector<CandidateSet> sets;
  Eigen::MatrixXd next, commands;

  explicit Workload(int trials) {
    std::mt19937_64 rng(0);
    f = hpn::models::DynamicsModel(kState, kAction, {hpn::models::DynamicsKind::kResidual, {256, 256}}, rng);
    f.set_noise(hpn::densities::DiagonalGaussian(Eigen::VectorXd::Constant(kState, 0.1)));
    g = hpn::models::HabitModel(kState, kCommand, kAction, kOperators, {{64, 64}}, rng);
    for (int k = 0; k < kOperators; ++k) {
      g.set_noise(k, hpn::densities::DiagonalGaussian(Eigen::VectorXd::Constant(kAction, 0.3)));
    }
    next.resize(kState, trials);
    commands.resize(kCommand, trials);
    for (int t = 0; t < trials; ++t) {
      CandidateSet s;
      s.states = Eigen::MatrixXd::NullaryExpr(kState, kCandidates, [&] { return hpn::StandardNormal(rng); });
      s.actions = Eigen::MatrixXd::NullaryExpr(kAction, kCandidates, [&] { return hpn::StandardNormal(rng); });
      s.true_index = static_cast<int>(hpn::UniformIndex(rng, kCandidates));
      next.col(t) = s.states.col(s.true_index) + 0.1 * s.actions.col(s.true_index);
      commands.col(t) = Eigen::VectorXd::NullaryExpr(kCommand, [&] { return hpn::StandardNormal(rng); });
      sets.push_back(std::move(s));
    }
  }
};

const Workload& GetWorkload() {
  static const Workload w(2048);
  return w;
}

void BM_ReverseScoring(benchmark::State& state) {
  const Workload& w = GetWorkload();
  const auto precision = state.range(0) == 32 ? hpn::Precision::kFloat32
                                              : hpn::Precision::kFloat64;
  const hpn::inference::CandidateScorer scorer(w.f, w.g, std::nullopt, precision);
  const int chunk = static_cast<int>(state.range(1));
  const int trials = static_cast<int>(w.sets.size());
  const int chunks = (trials + chunk - 1) / chunk;
  std::vector<double> mass(static_cast<size_t>(trials) * kOperators);
  for (auto _ : state) {
    tbb::parallel_for(0, chunks, [&](int c) {
      const int first = c * chunk, last = std::min(first + chunk, trials);
      std::vector<const CandidateSet*> sets;
      for (int t = first; t < last; ++t) sets.push_back(&w.sets[t]);
      const auto scores = scorer.Score(sets, w.next.middleCols(first, last - first),
                                       w.commands.middleCols(first, last - first));
      for (int t = first; t < last; ++t) {
        for (int k = 0; k < kOperators; ++k) {
          const auto p = hpn::inference::Posterior::FromLogJoint(
              scores[t - first].physics + scores[t - first].habit.row(k).transpose());
          mass[static_cast<size_t>(t) * kOperators + k] = p.Mass(w.sets[t].true_index);
        }
      }
    });
    benchmark::DoNotOptimize(mass.data());
  }
  const double candidates = static_cast<double>(state.iterations()) * trials * kCandidates;
  state.counters["candidates_per_second"] = benchmark::Counter(candidates, benchmark::Counter::kIsRate);
  state.counters["trials_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * trials, benchmark::Counter::kIsRate);
  state.counters["GFLOPs"] =
      benchmark::Counter(candidates * kFlopsPerCandidate * 1e-9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReverseScoring)->ArgNames({"bits", "chunk"})->ArgsProduct({{32, 64}, {16, 64}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);

// The habit densities' cost (docs/method.md §2): the batched scorer on 64 trials of the
// same shapes with the K habits of each density -- 0 gaussian, 1 mixture (C = 3), 2 flow
// (a 64-64 velocity field per operator, CVODES with the exact trace) -- in float64. The
// models are untrained: a flow's ODE steps depend on its field, so a trained flow's cost
// differs (the habit_densities notebook times trained ones beside this).
void BM_HabitDensity(benchmark::State& state) {
  const auto density = static_cast<hpn::models::HabitDensity>(state.range(0));
  const Workload& w = GetWorkload();
  std::mt19937_64 rng(1);
  hpn::models::HabitSpec spec{{64, 64}};
  spec.density = density;
  hpn::models::HabitModel g(kState, kCommand, kAction, kOperators, spec, rng);
  const hpn::inference::CandidateScorer scorer(w.f, g, std::nullopt, hpn::Precision::kFloat64);
  constexpr int kTrials = 64;
  std::vector<const CandidateSet*> sets;
  for (int t = 0; t < kTrials; ++t) sets.push_back(&w.sets[t]);
  for (auto _ : state) {
    benchmark::DoNotOptimize(scorer.Score(sets, w.next.leftCols(kTrials), w.commands.leftCols(kTrials)));
  }
  state.SetLabel(hpn::models::ToString(density));
  state.counters["candidates_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kTrials * kCandidates, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HabitDensity)->ArgName("density")->DenseRange(0, 2)->UseRealTime()->Unit(benchmark::kMillisecond);

// Only the GEMMs of the same workload, blocked the same way (256 columns per pass; f's
// three layers, then each habit's three), with buffers allocated once per thread.
template <typename Scalar>
struct GemmBuffers {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::vector<Matrix> f_weights, g_weights, activations;
  GemmBuffers() {
    const std::vector<int> f = {14, 256, 256, 7}, g = {14, 64, 64, 7};
    for (int l = 0; l < 3; ++l) {
      f_weights.push_back(Matrix::Constant(f[l + 1], f[l], Scalar(0.01)));
      g_weights.push_back(Matrix::Constant(g[l + 1], g[l], Scalar(0.01)));
    }
    for (int w : {14, 256, 256, 7, 64, 64, 7}) activations.push_back(Matrix::Ones(w, 256));
  }
};

template <typename Scalar>
void BM_GemmOfTheWorkload(benchmark::State& state) {
  const int trials = static_cast<int>(GetWorkload().sets.size());
  const int64_t blocks = static_cast<int64_t>(trials) * kCandidates / 256;
  tbb::enumerable_thread_specific<GemmBuffers<Scalar>> buffers;
  for (auto _ : state) {
    tbb::parallel_for(int64_t{0}, blocks, [&](int64_t) {
      GemmBuffers<Scalar>& b = buffers.local();
      auto& h = b.activations;
      h[1].noalias() = b.f_weights[0] * h[0];
      h[2].noalias() = b.f_weights[1] * h[1];
      h[3].noalias() = b.f_weights[2] * h[2];
      for (int k = 0; k < kOperators; ++k) {
        h[4].noalias() = b.g_weights[0] * h[0];
        h[5].noalias() = b.g_weights[1] * h[4];
        h[6].noalias() = b.g_weights[2] * h[5];
      }
      benchmark::DoNotOptimize(h[6].data());
    });
  }
  const double candidates = static_cast<double>(state.iterations()) * blocks * 256;
  state.counters["GFLOPs"] =
      benchmark::Counter(candidates * kFlopsPerCandidate * 1e-9, benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_GemmOfTheWorkload, float)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_GemmOfTheWorkload, double)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
