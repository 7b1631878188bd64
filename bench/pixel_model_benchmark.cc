// The nuisance arm's hot paths: frames rendered per second (MuJoCo through OSMesa), and
// the joint-primary pixel network's training step (forward, backward, Adam) and
// inference in images per second at 64 x 64, batch 64 -- the workload of
// bench/peers/pixel_model_torch.py, which measures the same network in PyTorch. Each
// reports GFLOP/s (forward FLOP x 3 for a training step). Arg: threads (oneTBB).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <random>

#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/pixel_network.h"
#include "hpn/models/networks/trainer.h"

namespace {

using hpn::models::PixelNetwork;

struct PixelBatch {
  std::vector<uint8_t> frames;
  Eigen::MatrixXf actions, joints, next_joints;
};

PixelBatch SyntheticBatch(const hpn::models::PixelNetworkSpec& s, int batch) {
  std::mt19937_64 rng(0);
  std::normal_distribution<float> normal;
  PixelBatch b;
  b.frames.resize(static_cast<size_t>(batch) * s.image_size * s.image_size * 3);
  for (uint8_t& v : b.frames) v = static_cast<uint8_t>(rng() % 256);  // noise: the speed does not depend on it
  b.actions = Eigen::MatrixXf::NullaryExpr(s.actions, batch, [&] { return normal(rng); });
  b.joints = Eigen::MatrixXf::NullaryExpr(s.joints, batch, [&] { return normal(rng); });
  b.next_joints = Eigen::MatrixXf::NullaryExpr(s.joints, batch, [&] { return normal(rng); });
  return b;
}

void SetRates(benchmark::State& state, int64_t images, double flops_per_image) {
  state.counters["images_per_second"] = benchmark::Counter(static_cast<double>(images), benchmark::Counter::kIsRate);
  state.counters["GFLOP_per_second"] =
      benchmark::Counter(static_cast<double>(images) * flops_per_image * 1e-9, benchmark::Counter::kIsRate);
}

void BM_PixelTrainStep(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(state.range(0)));
  const hpn::models::PixelNetworkSpec spec;  // 64 x 64, the peer's channels and widths
  const int batch = 64;
  std::mt19937_64 rng(1);
  PixelNetwork net(spec, rng);
  const PixelBatch b = SyntheticBatch(spec, batch);
  hpn::models::PixelNetworkWorkspace ws;
  hpn::models::TrainOptions options;
  options.final_learning_rate_fraction = 1.0;  // a constant rate: the step's cost is what is measured
  PixelNetwork::Gradients g = net.ZeroGradients();
  std::vector<int64_t> sizes;
  std::vector<hpn::models::BasicAdam<float>::Block> steps;
  for (int p = 0; p < hpn::models::kNumPixelParts; ++p) {
    auto& parameters = net.parameters(static_cast<hpn::models::PixelPart>(p));
    sizes.push_back(parameters.size());
    steps.push_back({&g[p], &parameters});
  }
  hpn::models::BasicAdam<float> adam(options, sizes, 1);
  int64_t images = 0;
  for (auto _ : state) {
    net.Forward(b.frames.data(), b.actions, batch, &ws);
    for (auto& v : g) v.setZero();
    net.Backward((ws.joints - b.joints) / batch, (ws.next_joints - b.next_joints) / batch, &ws, &g);
    adam.Step(steps);
    images += batch;
  }
  SetRates(state, images, 3.0 * static_cast<double>(spec.flops_per_image()));
}
BENCHMARK(BM_PixelTrainStep)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_PixelInference(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(state.range(0)));
  const hpn::models::PixelNetworkSpec spec;
  const int batch = 64;
  std::mt19937_64 rng(1);
  const PixelNetwork net(spec, rng);
  const PixelBatch b = SyntheticBatch(spec, batch);
  hpn::models::PixelNetworkWorkspace ws;
  int64_t images = 0;
  for (auto _ : state) {
    net.Forward(b.frames.data(), b.actions, batch, &ws);
    benchmark::DoNotOptimize(ws.next_joints.data());
    images += batch;
  }
  SetRates(state, images, static_cast<double>(spec.flops_per_image()));
}
BENCHMARK(BM_PixelInference)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// One frame of arm7's scene from cam0 under a drawn c (pose, draw, read back, blur, noise).
void BM_RenderArm7Frame(benchmark::State& state) {
  auto r = hpn::models::ObservationModel::Arm7({.image_size = static_cast<int>(state.range(0))});
  std::mt19937_64 rng(2);
  Eigen::VectorXd z(7);
  z << 0.3, -0.2, 0.1, -1.9, 0.2, 1.8, 0.5;
  int64_t frames = 0;
  for (auto _ : state) {
    z[0] += 0.01;
    benchmark::DoNotOptimize(r->Render(z, 0, hpn::models::NuisanceRanges{}.Sample(rng, r->nominal())).rgb.data());
    ++frames;
  }
  state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderArm7Frame)->ArgName("size")->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
