// The joint-primary pixel network: shapes, the encoder-frozen backward, and its
// gradients against finite differences in float64 (the float32 network is the same code).
#include <gtest/gtest.h>

#include <random>

#include "hpn/models/pixels/pixel_network.h"

namespace hpn::models {
namespace {

PixelNetworkSpec SmallSpec() {
  PixelNetworkSpec s;
  s.image_size = 16;
  s.channels = {4, 6, 5};
  s.latent = 8;
  s.probe_hidden = 6;
  s.delta_hidden = 9;
  s.joints = 3;
  s.actions = 2;
  return s;
}

template <typename Scalar>
struct Batch {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::vector<uint8_t> frames;
  Matrix actions, joints, next_joints;
};

template <typename Scalar = float>
Batch<Scalar> RandomBatch(const PixelNetworkSpec& s, int n, uint64_t seed) {
  using Matrix = typename Batch<Scalar>::Matrix;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Batch<Scalar> b;
  b.frames.resize(static_cast<size_t>(n) * s.image_size * s.image_size * 3);
  for (uint8_t& v : b.frames) v = static_cast<uint8_t>(rng() % 256);
  b.actions = Matrix::NullaryExpr(s.actions, n, [&] { return static_cast<Scalar>(normal(rng)); });
  b.joints = Matrix::NullaryExpr(s.joints, n, [&] { return static_cast<Scalar>(normal(rng)); });
  b.next_joints = Matrix::NullaryExpr(s.joints, n, [&] { return static_cast<Scalar>(normal(rng)); });
  return b;
}

// 0.5 |j_hat - j|^2 + 0.5 |j_hat' - j'|^2 summed; its gradients w.r.t. the outputs.
template <typename Scalar>
double Loss(const BasicPixelNetwork<Scalar>& net, const Batch<Scalar>& b, int n,
            BasicPixelNetworkWorkspace<Scalar>* ws) {
  net.Forward(b.frames.data(), b.actions, n, ws);
  return 0.5 * ((ws->joints - b.joints).squaredNorm() + (ws->next_joints - b.next_joints).squaredNorm());
}

TEST(PixelNetwork, ShapesAndFlopsMatchThePeer) {
  std::mt19937_64 rng(1);
  PixelNetworkSpec spec;  // the peer's network at 64 x 64
  EXPECT_EQ(spec.flops_per_image(), 19624320);  // bench/peers/pixel_model_torch.py prints the same count
  const PixelNetwork net(SmallSpec(), rng);
  const Batch<float> b = RandomBatch(net.spec(), 3, 2);
  PixelNetworkWorkspace ws;
  net.Forward(b.frames.data(), b.actions, 3, &ws);
  EXPECT_EQ(ws.joints.rows(), 3);
  EXPECT_EQ(ws.joints.cols(), 3);
  EXPECT_EQ(ws.latent().rows(), 8);
  EXPECT_THROW(net.Forward(b.frames.data(), b.actions.leftCols(2), 3, &ws), std::invalid_argument);
}

TEST(PixelNetwork, GradientsMatchFiniteDifferencesInFloat64) {
  std::mt19937_64 rng(3);
  BasicPixelNetwork<double> net(SmallSpec(), rng);
  const int n = 10;  // two parallel blocks
  const Batch<double> b = RandomBatch<double>(net.spec(), n, 4);
  BasicPixelNetworkWorkspace<double> ws;
  Loss(net, b, n, &ws);
  BasicPixelNetwork<double>::Gradients g = net.ZeroGradients();
  net.Backward(ws.joints - b.joints, ws.next_joints - b.next_joints, &ws, &g);
  const double h = 1e-6;
  for (int part = 0; part < kNumPixelParts; ++part) {
    Eigen::VectorXd& theta = net.parameters(static_cast<PixelPart>(part));
    for (int k = 0; k < 12; ++k) {
      const int i = static_cast<int>((static_cast<int64_t>(k) * 7919) % theta.size());
      const double saved = theta[i];
      theta[i] = saved + h;
      const double plus = Loss(net, b, n, &ws);
      theta[i] = saved - h;
      const double minus = Loss(net, b, n, &ws);
      theta[i] = saved;
      const double numeric = (plus - minus) / (2 * h);
      EXPECT_NEAR(g[part][i], numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "part " << part << ", parameter " << i;
    }
  }
}

TEST(PixelNetwork, AFrozenEncoderGetsNoGradientAndTheHeadsTheSame) {
  std::mt19937_64 rng(5);
  const PixelNetwork net(SmallSpec(), rng);
  const Batch<float> b = RandomBatch(net.spec(), 4, 6);
  PixelNetworkWorkspace ws;
  Loss(net, b, 4, &ws);
  PixelNetwork::Gradients full = net.ZeroGradients(), frozen = net.ZeroGradients();
  net.Backward(ws.joints - b.joints, ws.next_joints - b.next_joints, &ws, &full);
  Loss(net, b, 4, &ws);
  net.Backward(ws.joints - b.joints, ws.next_joints - b.next_joints, &ws, &frozen, /*encoder_frozen=*/true);
  for (PixelPart p : {PixelPart::kConv1, PixelPart::kConv2, PixelPart::kConv3, PixelPart::kFc}) {
    EXPECT_EQ(frozen[static_cast<int>(p)].squaredNorm(), 0.0f);
    EXPECT_GT(full[static_cast<int>(p)].squaredNorm(), 0.0f);
  }
  for (PixelPart p : {PixelPart::kProbe, PixelPart::kDelta}) {
    EXPECT_EQ(frozen[static_cast<int>(p)], full[static_cast<int>(p)]);
  }
}

}  // namespace
}  // namespace hpn::models
